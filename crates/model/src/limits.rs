//! The largest inputs railmodal reads, each checked before anything of its
//! size is allocated (docs/format.md, "Limits").
//!
//! Why these numbers: the matrices are dense, so memory grows with the
//! square of the DOFs and the eigen solution with their cube (1000 DOFs: a
//! few 8 MB matrices and about a second for `modes`); every response
//! channel holds one coefficient per rail input, so the rail links bound the
//! channels' size; the rest are far beyond any vehicle and keep a hostile
//! file from exhausting memory. The front ends read at most the file sizes
//! here (a larger file, or a device that never ends, is refused after that
//! many bytes).

use crate::Problem;
use crate::file::ModelFile;
use crate::locate::Seg;

/// The largest model or scenario file read, bytes (32 MiB).
pub const MAX_FILE_BYTES: u64 = 32 << 20;
/// The largest CSV read (a `ProfileFile`'s profile, a measured record),
/// bytes (512 MiB).
pub const MAX_DATA_FILE_BYTES: u64 = 512 << 20;
/// The most bodies a model has.
pub const MAX_BODIES: usize = 1000;
/// The most DOFs a model has.
pub const MAX_DOFS: usize = 1000;
/// The most links a model has.
pub const MAX_LINKS: usize = 100_000;
/// The most links on a rail (the response's inputs).
pub const MAX_RAIL_LINKS: usize = 1000;
/// The most sensors a model has.
pub const MAX_SENSORS: usize = 1000;
/// The most loads over all bodies.
pub const MAX_LOADS: usize = 100_000;
/// The most parameters a model has.
pub const MAX_PARAMETERS: usize = 10_000;
/// The most coefficients of the model's output rows: every DOF, sensor and
/// link has rows over the DOFs and the rail inputs, (DOFs + sensors +
/// links) × (DOFs + rail links) of them, and a response holds a few such
/// rows for each (10⁷: at most some hundreds of MB).
pub const MAX_OUTPUT_COEFFICIENTS: usize = 10_000_000;

/// Each count of `raw` above its limit: the list it is in, the problem.
pub(crate) fn model_limits(raw: &ModelFile) -> Vec<(Vec<Seg>, Problem)> {
    let rail_links = raw.links.iter().filter(|link| matches!(link.lower, crate::LowerFile::Rail(_))).count();
    let dofs: usize = raw.bodies.iter().map(|body| body.dofs.len()).sum();
    let loads: usize = raw.bodies.iter().map(|body| body.loads.len()).sum();
    let counts = [
        ("parameters", "parameters", raw.parameters.0.len(), MAX_PARAMETERS),
        ("bodies", "bodies", raw.bodies.len(), MAX_BODIES),
        ("bodies", "DOFs", dofs, MAX_DOFS),
        ("bodies", "loads", loads, MAX_LOADS),
        ("links", "links", raw.links.len(), MAX_LINKS),
        ("links", "links on a rail", rail_links, MAX_RAIL_LINKS),
        ("sensors", "sensors", raw.sensors.len(), MAX_SENSORS),
    ];
    let mut problems: Vec<(Vec<Seg>, Problem)> = counts
        .into_iter()
        .filter(|&(_, _, count, limit)| count > limit)
        .map(|(field, what, count, limit)| {
            (vec![Seg::Field(field)], Problem::TooLarge { what, count, limit })
        })
        .collect();
    let coefficients = (dofs + raw.sensors.len() + raw.links.len()).saturating_mul(dofs + rail_links);
    if problems.is_empty() && coefficients > MAX_OUTPUT_COEFFICIENTS {
        problems.push((
            vec![Seg::Field("links")],
            Problem::TooLarge {
                what: "output-row coefficients ((DOFs + sensors + links) × (DOFs + rail links))",
                count: coefficients,
                limit: MAX_OUTPUT_COEFFICIENTS,
            },
        ));
    }
    problems
}
