//! `railmodal static MODEL`: static equilibrium under gravity.

use std::fmt::Write as _;

use railmodal_report::StaticReport;

use crate::cli::{Format, StaticArgs};
use crate::commands::{json_text, readable_unit};
use crate::input::{self, Failure};
use railmodal_output::number::{exact, significant};
use railmodal_output::table::{Table, csv_field};

pub(crate) fn run(args: &StaticArgs) -> Result<String, Failure> {
    let loaded = input::model(&args.model)?;
    let report = StaticReport::new(&loaded.model).map_err(|error| loaded.report_failure(error))?;
    Ok(match args.format {
        Format::Text => report.text(),
        Format::Json => json_text(&report),
        Format::Csv => report.csv(),
    })
}

/// The renderings of a [`StaticReport`] (its JSON is its serialisation).
trait Render {
    fn text(&self) -> String;
    fn csv(&self) -> String;
}

impl Render for StaticReport {
    fn text(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "Static equilibrium of `{}` under gravity (g = {} m/s²) on level track\n",
            self.model, self.gravity
        );
        let mut dofs =
            Table::new(["DOF", "displacement", "unit"]).align(2, railmodal_output::table::Align::Left);
        for ((name, &kind), &value) in self.dofs.iter().zip(&self.kinds).zip(&self.displacement) {
            let (unit, factor) = readable_unit(kind);
            dofs.row(vec![name.clone(), significant(value * factor, 5), unit]);
        }
        dofs.render(&mut out);
        out.push('\n');
        let mut links = Table::new(["link", "upper", "lower", "k [kN/m]", "deflection [mm]", "force [kN]"])
            .align(1, railmodal_output::table::Align::Left)
            .align(2, railmodal_output::table::Align::Left);
        for link in &self.links {
            links.row(vec![
                link.name.clone(),
                link.upper.clone(),
                link.lower.clone(),
                significant(link.stiffness / 1e3, 5),
                significant(link.deflection * 1e3, 5),
                significant(link.force / 1e3, 5),
            ]);
        }
        links.render(&mut out);
        let _ = writeln!(
            out,
            "\nRail links carry {} kN in all; the vehicle weighs {} kN ({} kg).",
            significant(self.rail_force_sum / 1e3, 6),
            significant(self.total_weight / 1e3, 6),
            significant(self.mass, 6),
        );
        let _ = writeln!(
            out,
            "Condition number of the scaled stiffness matrix: {}",
            significant(self.stiffness_condition, 3)
        );
        out
    }

    fn csv(&self) -> String {
        let mut out = String::from("quantity,name,value,unit\n");
        for ((name, kind), &value) in self.dofs.iter().zip(&self.kinds).zip(&self.displacement) {
            let _ = writeln!(out, "displacement,{},{},{}", csv_field(name), exact(value), kind.unit());
        }
        for link in &self.links {
            let _ = writeln!(out, "deflection,{},{},m", csv_field(&link.name), exact(link.deflection));
            let _ = writeln!(out, "force,{},{},N", csv_field(&link.name), exact(link.force));
        }
        let _ = writeln!(out, "total_weight,,{},N", exact(self.total_weight));
        out
    }
}
