//! `frf`: a frequency response over its grid.

use std::fmt::Write as _;

use railmodal_report::{FrfReport, FrfSource};

use crate::Format;
use crate::table::{Cell, Table};

/// `report` as `format` (text, CSV or JSON, the JSON one line unless
/// `indented`) writes it; [`frf_archive`] writes the `.npz`.
///
/// # Panics
/// For the formats `frf` does not offer as text.
pub fn frf(report: &FrfReport, format: Format, indented: bool) -> String {
    match format {
        Format::Text => text(report),
        Format::Csv => {
            let mut table = Table::new(["frequency_hz", "magnitude", "phase_deg", "real", "imaginary"]);
            for i in 0..report.frequency_hz.len() {
                table.row(
                    [
                        report.frequency_hz[i],
                        report.magnitude[i],
                        report.phase_deg[i],
                        report.real[i],
                        report.imaginary[i],
                    ]
                    .map(Cell::exact)
                    .to_vec(),
                );
            }
            let mut out = String::new();
            table.print(Format::Csv, &mut out);
            out
        }
        Format::Json => crate::json::series(report, indented),
        Format::Markdown | Format::Latex | Format::Npz => super::not_offered("frf", format),
    }
}

/// The response as an `.npz`: the CSV's columns as float64 arrays, and
/// `metadata.json` with the model, the input, the output and its unit.
pub fn frf_archive(report: &FrfReport) -> Result<Vec<u8>, String> {
    #[derive(serde::Serialize)]
    struct Metadata<'a> {
        input: String,
        model: &'a str,
        output: &'a str,
        unit: &'a str,
    }
    let metadata = Metadata {
        input: report.source.describe(),
        model: &report.model,
        output: &report.output,
        unit: report.unit.as_str(),
    };
    let metadata = serde_json::to_string(&metadata).map_err(|error| format!("internal error: {error}"))?;
    let columns = [
        ("frequency_hz", report.frequency_hz.as_slice()),
        ("magnitude", report.magnitude.as_slice()),
        ("phase_deg", report.phase_deg.as_slice()),
        ("real", report.real.as_slice()),
        ("imaginary", report.imaginary.as_slice()),
    ];
    crate::npz(columns, &metadata)
}

fn text(report: &FrfReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Frequency response of `{}` to {} ({}), unit {}",
        report.output,
        report.source.describe(),
        report.model,
        report.unit
    );
    let rows = report.frequency_hz.iter().zip(&report.magnitude).zip(&report.phase_deg);
    if let FrfSource::Track { speed, .. } = report.source {
        let _ = writeln!(
            out,
            "wavelength λ = V/f; phase relative to the track height under the vehicle origin (x = 0)"
        );
        let _ = writeln!(out);
        let mut table = Table::new(["f [Hz]", "λ [m]", "|H|", "phase [°]"]);
        for ((f, magnitude), phase) in rows {
            let wavelength = if *f > 0.0 { Cell::significant(speed / f, 5) } else { Cell::plain("∞") };
            table.row(vec![
                Cell::significant(*f, 5),
                wavelength,
                Cell::significant(*magnitude, 5),
                Cell::decimals(*phase, 2),
            ]);
        }
        table.print(Format::Text, &mut out);
        return out;
    }
    let _ = writeln!(out);
    let mut table = Table::new(["f [Hz]", "|H|", "phase [°]"]);
    for ((f, magnitude), phase) in rows {
        table.row(vec![
            Cell::significant(*f, 5),
            Cell::significant(*magnitude, 5),
            Cell::decimals(*phase, 2),
        ]);
    }
    table.print(Format::Text, &mut out);
    out
}
