//! `respond`: the run's summary.

use std::fmt::Write as _;

use railmodal_report::{Field, Flight, RunSummary, WheelSummary};
use railmodal_response::ContactMode;

use crate::Format;
use crate::number::significant;
use crate::table::{Cell, Table};

/// The run's summary as text: the modal basis, the extremes (where the
/// summary has them) and wheel contact, a request's field named by `name`
/// (a front end's flag or keyword).
pub fn respond_summary(summary: &RunSummary, name: impl Fn(Field) -> String) -> String {
    let mut out = String::new();
    let one_sided = summary.contact == ContactMode::OneSided.as_str();
    let contact = if one_sided {
        format!(
            "one-sided contact ({} lift-offs and touchdowns, {} contact regime{})",
            summary.contact_events,
            summary.contact_regimes,
            if summary.contact_regimes == 1 { "" } else { "s" }
        )
    } else {
        "linear contact (every wheel bonded)".to_owned()
    };
    let _ = writeln!(
        out,
        "respond: `{}` over `{}`: {} samples, t = 0 … {} s, {} breakpoints and events; {}; {} (κ = {}; \
         phases to {} rad by the end)",
        summary.model,
        summary.scenario,
        summary.samples,
        significant(summary.end(), 6),
        summary.breakpoints,
        contact,
        summary.modal_basis,
        significant(summary.modal_condition_number, 3),
        significant(summary.phase_accuracy_rad, 2)
    );
    if summary.breakpoints == 0 {
        let _ = writeln!(
            out,
            "note: no track feature reaches a wheel between t = 0 and {} s: the vehicle stays at rest \
             (check the scenario's `start`, `speed` and `duration` against the profiles' positions)",
            significant(summary.end(), 6)
        );
    }
    if let Some(peaks) = &summary.extremes {
        let _ =
            writeln!(out, "\nExtremes over the grid and both limits of every breakpoint (`-`: just before):");
        let mut table = Table::new(["channel", "unit", "min", "at t [s]", "max", "at t [s]"]);
        for peak in peaks {
            let time = |t: f64, before: bool| {
                Cell::plain(format!("{}{}", significant(t, 6), if before { "-" } else { "" }))
            };
            table.row(vec![
                Cell::name(&peak.name),
                Cell::plain(peak.unit),
                Cell::significant(peak.minimum, 5),
                time(peak.time_of_minimum, peak.minimum_just_before),
                Cell::significant(peak.maximum, 5),
                time(peak.time_of_maximum, peak.maximum_just_before),
            ]);
        }
        table.print(Format::Text, &mut out);
    }
    if !summary.wheels.is_empty() {
        wheel_table(summary, one_sided, &name, &mut out);
    }
    out
}

/// The wheel table: the same first columns in both modes, then the flights
/// (one-sided) or the intervals of tension (linear).
fn wheel_table(summary: &RunSummary, one_sided: bool, name: &dyn Fn(Field) -> String, out: &mut String) {
    let _ = writeln!(
        out,
        "{}",
        if one_sided {
            "\nWheel–rail contact (one-sided: static + dynamic force, compression positive):"
        } else {
            "\nWheel–rail forces (static + dynamic, compression positive; linear: wheels bonded):"
        }
    );
    let mut headers = vec!["wheel", "Q₀ [kN]", "Q_min [kN]", "at t [s]", "ΔQ/Q₀"];
    if one_sided {
        headers.extend(["flights", "in air [s]", "max rise [mm]", "at t [s]"]);
    } else {
        headers.push("rail in tension");
    }
    let mut table = Table::new(headers);
    for wheel in &summary.wheels {
        let mut cells = vec![
            Cell::name(&wheel.link),
            Cell::significant(wheel.static_force / 1e3, 5),
            Cell::significant(wheel.minimum_force / 1e3, 5),
            Cell::significant(wheel.time_of_minimum, 6),
            wheel.unloading_ratio.map_or(Cell::plain("—"), |ratio| Cell::decimals(ratio, 3)),
            Cell::plain(losses_text(wheel)),
        ];
        if one_sided {
            let rise = wheel.time_of_largest_rise.zip(wheel.largest_rise);
            cells.extend([
                match wheel.time_in_air {
                    Some(time) if !wheel.contact_lost.is_empty() => Cell::significant(time, 4),
                    _ => Cell::plain("0"),
                },
                rise.map_or(Cell::plain("—"), |(_, rise)| Cell::significant(rise * 1e3, 4)),
                rise.map_or(Cell::plain("—"), |(time, _)| Cell::significant(time, 6)),
            ]);
        }
        table.row(cells);
    }
    table.print(Format::Text, out);
    if let (Some(Some(wheel)), Some(Some(start))) =
        (&summary.first_tension_wheel, summary.linear_model_valid_until)
    {
        let _ = writeln!(
            out,
            "\nwarning: the rail pulls wheel `{wheel}` down from t = {} s: a real wheel lifts there, and the \
             linear model describes no real vehicle after that instant; rerun with {}",
            significant(start, 9),
            name(Field::OneSidedContact)
        );
    }
}

fn losses_text(wheel: &WheelSummary) -> String {
    if wheel.contact_lost.is_empty() {
        return "no".to_owned();
    }
    let intervals: Vec<String> = wheel
        .contact_lost
        .iter()
        .take(3)
        .map(|loss: &Flight| {
            let end = if loss.until_end_of_record { "end".to_owned() } else { significant(loss.end, 6) };
            format!("{}–{end} s", significant(loss.start, 6))
        })
        .collect();
    let more = wheel.contact_lost.len().saturating_sub(3);
    // Shown as `start–end s` each: lift-off to touchdown (one-sided) or the
    // interval of tension (linear).
    if more > 0 { format!("{} (+{more} more)", intervals.join(", ")) } else { intervals.join(", ") }
}
