//! One module per subcommand; each returns the text for standard output.

pub(crate) mod check;
pub(crate) mod frf;
pub(crate) mod matrices;
pub(crate) mod modes;
pub(crate) mod polynomial;
pub(crate) mod respond;
pub(crate) mod statics;
pub(crate) mod sweep;
pub(crate) mod symbolic;
pub(crate) mod verify;

/// The unit of a DOF's displacement and the factor to show it in
/// readable units (mm, mrad).
pub(crate) fn readable_unit(dof_name: &str) -> (&'static str, f64) {
    if dof_name.ends_with(".bounce") { ("mm", 1e3) } else { ("mrad", 1e3) }
}

/// What a link's lower end is attached to, for tables and JSON.
pub(crate) fn lower_name(model: &railmodal_model::Model, lower: railmodal_model::LinkEnd) -> String {
    match lower {
        railmodal_model::LinkEnd::Body(body) => model.bodies[body].name.clone(),
        railmodal_model::LinkEnd::Rail(rail) => format!("{rail} rail"),
    }
}

/// Pretty JSON with a final newline.
pub(crate) fn json_text(value: &serde_json::Value) -> String {
    let mut text = serde_json::to_string_pretty(value).unwrap_or_else(|error| panic!("JSON output: {error}"));
    text.push('\n');
    text
}
