//! `static`: the static equilibrium under gravity.

use std::fmt::Write as _;

use railmodal_model::DofKind;
use railmodal_report::StaticReport;

use crate::Format;
use crate::number::significant;
use crate::table::{Align, Cell, Table};

/// `report` as `format` (text, JSON or CSV) writes it.
///
/// # Panics
/// For the formats `static` does not offer.
pub fn statics(report: &StaticReport, format: Format) -> String {
    match format {
        Format::Text => text(report),
        Format::Json => crate::json::pretty(report),
        Format::Csv => csv(report),
        Format::Markdown | Format::Latex | Format::Npz => super::not_offered("static", format),
    }
}

/// The unit to show a displacement in the DOF kind `kind` in, and the
/// factor from its SI unit ([`DofKind::unit`]): thousandths of it (mm,
/// mrad).
fn readable_unit(kind: DofKind) -> (String, f64) {
    (format!("m{}", kind.unit()), 1e3)
}

/// A [`StaticReport`] as text: the DOFs' displacements and the links'
/// deflections and forces, in readable units.
fn text(report: &StaticReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Static equilibrium of `{}` under gravity (g = {} m/s²) on level track\n",
        report.model, report.gravity
    );
    let mut dofs = Table::new(["DOF", "displacement", "unit"]).align(2, Align::Left);
    for ((name, &kind), &value) in report.dofs.iter().zip(&report.kinds).zip(&report.displacement) {
        let (unit, factor) = readable_unit(kind);
        dofs.row(vec![Cell::name(name), Cell::significant(value * factor, 5), Cell::plain(unit)]);
    }
    dofs.print(Format::Text, &mut out);
    out.push('\n');
    let mut links = Table::new(["link", "upper", "lower", "k [kN/m]", "deflection [mm]", "force [kN]"])
        .align(1, Align::Left)
        .align(2, Align::Left);
    for link in &report.links {
        links.row(vec![
            Cell::name(&link.name),
            Cell::name(&link.upper),
            Cell::name(&link.lower),
            Cell::significant(link.stiffness / 1e3, 5),
            Cell::significant(link.deflection * 1e3, 5),
            Cell::significant(link.force / 1e3, 5),
        ]);
    }
    links.print(Format::Text, &mut out);
    let _ = writeln!(
        out,
        "\nRail links carry {} kN in all; the vehicle weighs {} kN ({} kg).",
        significant(report.rail_force_sum / 1e3, 6),
        significant(report.total_weight / 1e3, 6),
        significant(report.mass, 6),
    );
    let _ = writeln!(
        out,
        "Condition number of the scaled stiffness matrix: {}",
        significant(report.stiffness_condition, 3)
    );
    out
}

/// A [`StaticReport`]'s CSV, long form: `quantity,name,value,unit`, SI.
fn csv(report: &StaticReport) -> String {
    let mut table = Table::new(["quantity", "name", "value", "unit"]);
    for ((name, kind), &value) in report.dofs.iter().zip(&report.kinds).zip(&report.displacement) {
        table.row(vec![
            Cell::plain("displacement"),
            Cell::name(name),
            Cell::exact(value),
            Cell::plain(kind.unit()),
        ]);
    }
    for link in &report.links {
        table.row(vec![
            Cell::plain("deflection"),
            Cell::name(&link.name),
            Cell::exact(link.deflection),
            Cell::plain("m"),
        ]);
        table.row(vec![
            Cell::plain("force"),
            Cell::name(&link.name),
            Cell::exact(link.force),
            Cell::plain("N"),
        ]);
    }
    table.row(vec![
        Cell::plain("total_weight"),
        Cell::Empty,
        Cell::exact(report.total_weight),
        Cell::plain("N"),
    ]);
    let mut out = String::new();
    table.print(Format::Csv, &mut out);
    out
}
