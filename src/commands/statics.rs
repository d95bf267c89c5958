//! `railmodal static MODEL`: static equilibrium under gravity.

use std::fmt::Write as _;

use railmodal_report::StaticReport;

use crate::cli::{Format, StaticArgs};
use crate::commands::{json_text, readable_unit};
use crate::input::{self, Failure};
use railmodal_output::number::significant;
use railmodal_output::table::{Align, Cell, Table};

pub(crate) fn run(args: &StaticArgs) -> Result<String, Failure> {
    let loaded = input::model(&args.model)?;
    let report = StaticReport::new(&loaded.model).map_err(|error| loaded.report_failure(error))?;
    Ok(match args.format {
        Format::Text => text(&report),
        Format::Json => json_text(&report),
        Format::Csv => csv(&report),
        format => unreachable!("static does not offer {format}"),
    })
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
