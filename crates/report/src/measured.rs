//! A measured record: a CSV of times and channels, as `compare` and `fit`
//! read it. The header's first column is `t` (s), the others are named as
//! railmodal's channels (SI units); one row per instant, the times
//! increasing. Every problem is located at its cell.

use std::ops::Range;

use railmodal_model::{CsvRow, Location, ModelError, ModelErrors, Problem, csv_rows};
use railmodal_response::Channel;

/// A measured record.
#[derive(Clone, Debug)]
pub struct MeasuredRecord {
    /// The file's name in messages.
    pub file: String,
    /// The instants, s, increasing.
    pub times: Vec<f64>,
    /// Each measured channel: its name and its values at `times`.
    pub channels: Vec<(String, Vec<f64>)>,
    /// The byte range of each channel's header cell, for messages.
    header: Vec<Range<usize>>,
}

impl MeasuredRecord {
    /// Reads `text` (the file `file`): every problem located.
    pub fn from_csv(file: &str, text: &str) -> Result<Self, ModelErrors> {
        let mut problems: Vec<ModelError> = Vec::new();
        let problem = |span: Range<usize>, message: String, help: &str| ModelError {
            file: file.to_owned(),
            location: Location::from_span(text, span),
            problem: Problem::Measured { message, help: help.to_owned() },
        };
        let rows: Vec<CsvRow<'_>> = csv_rows(text).collect();
        let Some(header_row) = rows.first() else {
            let span = 0..text.len().min(1);
            return Err(ModelErrors(vec![problem(
                span,
                "the measured record is empty".to_owned(),
                "write a header `t,<channel>,…` and one row per instant",
            )]));
        };
        let header = &header_row.cells;
        if header[0].0 != "t" {
            problems.push(problem(
                header[0].1.clone(),
                format!("the first column is `{}`, not `t`", header[0].0),
                "the first column holds the times, s, and is named `t`",
            ));
        }
        if header.len() < 2 {
            problems.push(problem(
                header[0].1.clone(),
                "the record has no channel besides `t`".to_owned(),
                "add columns named as railmodal's channels, e.g. `t,body.bounce`",
            ));
        }
        for (index, (name, span)) in header.iter().enumerate().skip(1) {
            if name.is_empty() {
                problems.push(problem(
                    span.clone(),
                    format!("column {} has no name", index + 1),
                    "name every column as a channel",
                ));
            } else if header[1..index].iter().any(|(other, _)| other == name) {
                problems.push(problem(
                    span.clone(),
                    format!("the channel `{name}` is measured twice"),
                    "keep one column per channel",
                ));
            }
        }
        let mut times = Vec::new();
        let mut values: Vec<Vec<f64>> = vec![Vec::new(); header.len().saturating_sub(1)];
        for line in &rows[1..] {
            let row = &line.cells;
            if row.len() != header.len() {
                problems.push(problem(
                    line.span.clone(),
                    format!("this row has {} cells, the header {}", row.len(), header.len()),
                    "give every row a value for `t` and for each channel",
                ));
                continue;
            }
            for (column, (cell, span)) in row.iter().enumerate() {
                match cell.parse::<f64>() {
                    Ok(value) if value.is_finite() => {
                        if column == 0 {
                            if value < 0.0 || times.last().is_some_and(|&last| value <= last) {
                                problems.push(problem(
                                    span.clone(),
                                    format!("the time {value} s does not follow the row before"),
                                    "list the rows by increasing time, from t ≥ 0",
                                ));
                            }
                            times.push(value);
                        } else {
                            values[column - 1].push(value);
                        }
                    }
                    _ => problems.push(problem(
                        span.clone(),
                        format!("`{cell}` is not a finite number"),
                        "write every value as a number in SI units (a blank or `nan` has no place in a fit)",
                    )),
                }
            }
            if problems.len() >= 20 {
                break;
            }
        }
        if rows.len() < 2 {
            problems.push(problem(
                header[0].1.clone(),
                "the record has a header but no rows".to_owned(),
                "add one row per instant",
            ));
        }
        if !problems.is_empty() {
            return Err(ModelErrors(problems));
        }
        Ok(MeasuredRecord {
            file: file.to_owned(),
            times,
            channels: header.iter().skip(1).map(|(name, _)| name.to_string()).zip(values).collect(),
            header: header.iter().skip(1).map(|(_, span)| span.clone()).collect(),
        })
    }

    /// A record from columns already in memory (from Python, say): `times`
    /// increasing from t ≥ 0, every channel as long and finite. `file`
    /// names it in reports.
    pub fn from_columns(
        file: &str,
        times: Vec<f64>,
        channels: Vec<(String, Vec<f64>)>,
    ) -> Result<Self, crate::ReportError> {
        let bad = |message: String| crate::ReportError::request(message, None);
        if times.is_empty() || channels.is_empty() {
            return Err(bad("a measured record needs times and at least one channel".to_owned()));
        }
        if let Some(index) = (0..times.len())
            .find(|&i| !times[i].is_finite() || times[i] < 0.0 || (i > 0 && times[i] <= times[i - 1]))
        {
            return Err(bad(format!(
                "the measured time {} (row {index}) does not follow the one before",
                times[index]
            )));
        }
        for (name, values) in &channels {
            if values.len() != times.len() {
                return Err(bad(format!(
                    "channel `{name}` has {} values for {} times",
                    values.len(),
                    times.len()
                )));
            }
            if let Some(value) = values.iter().find(|v| !v.is_finite()) {
                return Err(bad(format!("channel `{name}` holds {value}, not a finite number")));
            }
        }
        let header = vec![0..0; channels.len()];
        Ok(MeasuredRecord { file: file.to_owned(), times, channels, header })
    }

    /// Renames columns all at once, each pair `(column, channel)`: a
    /// simultaneous renaming, so `A → B` with `B → A` swaps the two columns
    /// rather than undoing the first. Refused with the name: a column the
    /// record does not have, or one renamed twice. Two columns left with
    /// one name are found by [`MeasuredRecord::check_channels`], located.
    pub fn rename_columns(&mut self, renames: &[(&str, &str)]) -> Result<(), crate::ReportError> {
        for (index, (column, _)) in renames.iter().enumerate() {
            if renames[..index].iter().any(|(other, _)| other == column) {
                return Err(crate::ReportError::request(
                    format!("the column `{column}` is renamed twice"),
                    Some("rename each measured column once".into()),
                ));
            }
            if !self.channels.iter().any(|(name, _)| name == column) {
                let columns: Vec<&str> = self.channels.iter().map(|(name, _)| name.as_str()).collect();
                return Err(crate::ReportError::request(
                    format!("the record has no column `{column}`"),
                    Some(format!("its columns are: {}", columns.join(", ")).into()),
                ));
            }
        }
        for (name, _) in &mut self.channels {
            if let Some((_, channel)) = renames.iter().find(|(column, _)| column == name) {
                *name = (*channel).to_owned();
            }
        }
        Ok(())
    }

    /// Whether every measured channel is one of `known` (the model's
    /// channels), each unknown name located at its header cell with the
    /// closest known names suggested; `text` is the file's contents.
    pub fn check_channels(&self, text: &str, known: &[Channel]) -> Result<(), ModelErrors> {
        let names: Vec<String> = known.iter().map(|channel| channel.name.clone()).collect();
        let problem = |span: &Range<usize>, message: String, help: String| ModelError {
            file: self.file.clone(),
            location: Location::from_span(text, span.clone()),
            problem: Problem::Measured { message, help },
        };
        let mut problems = Vec::new();
        for (index, ((name, _), span)) in self.channels.iter().zip(&self.header).enumerate() {
            // A renaming can give two columns one name, which the file's
            // own header check could not see. Regression: `compare` and
            // `fit` panicked on such a record.
            if self.channels[..index].iter().any(|(other, _)| other == name) {
                problems.push(problem(
                    span,
                    format!("the channel `{name}` is measured twice"),
                    "keep one column per channel: this column was renamed to another's name".to_owned(),
                ));
            }
        }
        for ((name, _), span) in self.channels.iter().zip(&self.header) {
            if names.contains(name) {
                continue;
            }
            let help = match railmodal_model::closest_name(name, &names) {
                Some(close) => format!("did you mean `{close}`?"),
                None => "name the column as `respond` names its channels (`body.bounce`, `3L:acceleration`, \
                         `primary-11L:deflection`)"
                    .to_owned(),
            };
            problems.push(problem(span, format!("`{name}` is not a channel of the model"), help));
        }
        if problems.is_empty() { Ok(()) } else { Err(ModelErrors(problems)) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A spreadsheet's export: quoted names and values, CRLF, a quoted
    /// cell holding a comma; the same record as written plainly, and a
    /// problem in a quoted cell is located at its quote.
    #[test]
    fn quoted_cells_read_as_plain_ones() {
        let plain = MeasuredRecord::from_csv("m.csv", "t,body.bounce\n0,1e-3\n0.5,-2\n").expect("valid");
        let quoted =
            MeasuredRecord::from_csv("m.csv", "\"t\",\"body.bounce\"\r\n\"0\",1e-3\r\n0.5,\"-2\"\r\n")
                .expect("valid");
        assert_eq!((quoted.times, quoted.channels), (plain.times, plain.channels));
        let errors = MeasuredRecord::from_csv("m.csv", "t,a\n0,\"1,5\"\n").expect_err("not a number");
        assert_eq!(errors.0.len(), 1, "{errors}");
        assert_eq!((errors.0[0].location.line, errors.0[0].location.column), (2, 3), "{errors}");
        assert!(errors.to_string().contains("`1,5` is not a finite number"), "{errors}");
    }

    #[test]
    fn a_record_reads_its_columns_and_locates_every_problem() {
        let record =
            MeasuredRecord::from_csv("m.csv", "\u{feff}t, body.bounce\n0,1e-3\n0.5, -2\n\n").expect("valid");
        assert_eq!(record.times, [0.0, 0.5]);
        assert_eq!(record.channels, [("body.bounce".to_owned(), vec![1e-3, -2.0])]);
        let errors =
            MeasuredRecord::from_csv("m.csv", "time,a,a\n0,1,2\n0,x,2\n1,2\n").expect_err("invalid").0;
        let messages: Vec<(usize, usize, String)> =
            errors.iter().map(|e| (e.location.line, e.location.column, e.problem.to_string())).collect();
        assert_eq!(
            messages,
            [
                (1, 1, "the first column is `time`, not `t`".to_owned()),
                (1, 8, "the channel `a` is measured twice".to_owned()),
                (3, 1, "the time 0 s does not follow the row before".to_owned()),
                (3, 3, "`x` is not a finite number".to_owned()),
                (4, 1, "this row has 2 cells, the header 3".to_owned()),
            ]
        );
    }
}
