//! A response's columnar JSON, written as its blocks of rows are computed.
//!
//! The layout is a channel's whole column after another's
//! (`{"channels":[{…,"values":[…]},…],…,"t":[…]}`), while the samples come
//! a block of rows at a time: each channel's text waits in its own buffer,
//! and when the buffers together pass a budget they are appended to one
//! spill file (beside the output; unlinked at once where the system
//! allows, so nothing is left behind), each channel remembering where its
//! pieces went. At the end the columns are copied out in order. Memory is
//! the budget and a block, whatever the record's length; a record whose
//! text fits the budget never touches the spill file.
//!
//! The bytes are those `serde_json::to_string` gives for the whole report
//! (numbers as zmij's shortest text, `null` for a non-finite one, names
//! escaped by serde_json): a test holds the two against each other.

use std::fs::File;
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use faer::MatRef;
use railmodal_duhamel::Grid;
use railmodal_report::{RowWriter, RunSummary};
use railmodal_response::Channel;

/// The text held in memory before it is spilled: 16 MiB (a few hundred
/// kilobytes a channel for the wagon's 85, so that reading the pieces back
/// is a few hundred reads, not millions).
pub const SPILL_BUDGET: usize = 16 << 20;

/// [`RowWriter`] for the compact columnar JSON of a run on its grid.
pub struct JsonColumns {
    channels: Vec<Channel>,
    grid: Option<Grid>,
    /// Each channel's values not yet spilled, comma-separated.
    pending: Vec<Vec<u8>>,
    pending_bytes: usize,
    budget: usize,
    /// Where the spill file is made, when it is needed.
    directory: PathBuf,
    spill: Option<Spill>,
}

impl std::fmt::Debug for JsonColumns {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("JsonColumns")
            .field("channels", &self.channels.len())
            .field("pending_bytes", &self.pending_bytes)
            .field("budget", &self.budget)
            .field("spilled", &self.spill.is_some())
            .finish_non_exhaustive()
    }
}

/// The spilled text: one file, and each channel's pieces in it in order.
struct Spill {
    file: File,
    /// Its path while it still has one (systems that cannot unlink an open
    /// file remove it when the spill is dropped).
    path: Option<PathBuf>,
    pieces: Vec<Vec<(u64, usize)>>,
    length: u64,
}

impl Drop for Spill {
    fn drop(&mut self) {
        if let Some(path) = &self.path {
            let _ = std::fs::remove_file(path);
            crate::staging::unregister(path);
        }
    }
}

impl JsonColumns {
    /// A writer whose text waits in memory up to `budget` bytes and then
    /// spills into a file made in `directory`.
    pub fn new(directory: &Path, budget: usize) -> Self {
        JsonColumns {
            channels: Vec::new(),
            grid: None,
            pending: Vec::new(),
            pending_bytes: 0,
            budget,
            directory: directory.to_owned(),
            spill: None,
        }
    }

    fn spill(&mut self) -> std::io::Result<()> {
        let spill = match &mut self.spill {
            Some(spill) => spill,
            None => {
                let spill = Spill::create(&self.directory, self.pending.len())?;
                self.spill.insert(spill)
            }
        };
        for (c, text) in self.pending.iter_mut().enumerate() {
            if text.is_empty() {
                continue;
            }
            spill.file.write_all(text)?;
            spill.pieces[c].push((spill.length, text.len()));
            spill.length += text.len() as u64;
            text.clear();
        }
        self.pending_bytes = 0;
        Ok(())
    }

    /// The whole JSON, with the run's `summary` (the model's and the
    /// scenario's names are its), into `out`, then a newline.
    pub fn finish(mut self, summary: &RunSummary, out: &mut impl Write) -> std::io::Result<()> {
        out.write_all(b"{\"channels\":[")?;
        let mut piece = Vec::new();
        for (c, channel) in self.channels.iter().enumerate() {
            if c > 0 {
                out.write_all(b",")?;
            }
            out.write_all(b"{\"measure\":")?;
            json(&channel.measure.as_str(), out)?;
            out.write_all(b",\"name\":")?;
            json(&channel.name, out)?;
            out.write_all(b",\"unit\":")?;
            json(&channel.unit, out)?;
            out.write_all(b",\"values\":[")?;
            if let Some(spill) = &mut self.spill {
                for &(offset, length) in &spill.pieces[c] {
                    piece.resize(length, 0);
                    spill.file.seek(SeekFrom::Start(offset))?;
                    spill.file.read_exact(&mut piece)?;
                    out.write_all(&piece)?;
                }
            }
            out.write_all(&self.pending[c])?;
            out.write_all(b"]}")?;
        }
        out.write_all(b"],\"model\":")?;
        json(&summary.model, out)?;
        out.write_all(b",\"scenario\":")?;
        json(&summary.scenario, out)?;
        out.write_all(b",\"summary\":")?;
        json(summary, out)?;
        out.write_all(b",\"t\":[")?;
        let grid = self.grid.expect("the stream writes its header before it ends");
        let mut text = Vec::with_capacity(1 << 16);
        let instants = grid.instants();
        for s in 0..grid.count {
            if s > 0 {
                text.push(b',');
            }
            push_number(&mut text, instants.time(s));
            if text.len() >= 1 << 16 {
                out.write_all(&text)?;
                text.clear();
            }
        }
        out.write_all(&text)?;
        out.write_all(b"]}\n")?;
        out.flush()
    }
}

impl Spill {
    fn create(directory: &Path, channels: usize) -> std::io::Result<Self> {
        let (file, path) = crate::staging::create_exclusive(directory, ".railmodal-json.", ".spill")?;
        // Where an open file can lose its name, it does at once: nothing is
        // left behind, whatever stops the run.
        // Elsewhere it goes when the spill does, or with the outputs'
        // temporaries if the run is interrupted.
        let path = if cfg!(unix) && std::fs::remove_file(&path).is_ok() {
            None
        } else {
            crate::staging::register(&path);
            Some(path)
        };
        Ok(Spill { file, path, pieces: vec![Vec::new(); channels], length: 0 })
    }
}

/// `value` as indented JSON and a newline: a report's JSON.
///
/// # Panics
/// If `value` cannot be JSON (a map with keys that are not text): no
/// report is such.
pub fn pretty(value: &impl serde::Serialize) -> String {
    let mut text = serde_json::to_string_pretty(value).unwrap_or_else(|error| panic!("JSON output: {error}"));
    text.push('\n');
    text
}

/// A series as JSON (`respond`, `sweep`, `frf`): compact, one line and a
/// newline, unless `indented` asks for [`pretty`]'s form.
///
/// # Panics
/// As [`pretty`].
pub fn series(value: &impl serde::Serialize, indented: bool) -> String {
    if indented {
        return pretty(value);
    }
    let mut text = serde_json::to_string(value).unwrap_or_else(|error| panic!("JSON output: {error}"));
    text.push('\n');
    text
}

/// `value` as serde_json writes it.
fn json<W: Write>(value: &(impl serde::Serialize + ?Sized), out: &mut W) -> std::io::Result<()> {
    serde_json::to_writer(&mut *out, value).map_err(std::io::Error::other)
}

/// `value` as serde_json writes an f64: zmij's shortest text, `null` if it
/// is not finite.
fn push_number(out: &mut Vec<u8>, value: f64) {
    if value.is_finite() {
        out.extend_from_slice(zmij::Buffer::new().format_finite(value).as_bytes());
    } else {
        out.extend_from_slice(b"null");
    }
}

impl RowWriter for JsonColumns {
    type Error = std::io::Error;

    fn header(&mut self, channels: &[Channel], grid: Grid) -> std::io::Result<()> {
        self.channels = channels.to_vec();
        self.grid = Some(grid);
        self.pending = vec![Vec::new(); channels.len()];
        Ok(())
    }

    fn rows(&mut self, start: usize, _: &[f64], values: MatRef<'_, f64>) -> std::io::Result<()> {
        for (c, text) in self.pending.iter_mut().enumerate() {
            let before = text.len();
            for (row, &value) in values.col(c).iter().enumerate() {
                if start + row > 0 {
                    text.push(b',');
                }
                push_number(text, value);
            }
            self.pending_bytes += text.len() - before;
        }
        if self.pending_bytes >= self.budget {
            self.spill()?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use railmodal_catalogue as catalogue;
    use railmodal_report::{RespondReport, RespondRequest};
    use railmodal_response::ContactMode;

    use super::*;

    /// The streamed JSON is the held report's `serde_json` text byte for
    /// byte: with the text in memory, and spilled at every block (a budget
    /// of one byte) and every few blocks; linear and one-sided, absolute;
    /// and the spill file is gone afterwards.
    #[test]
    fn streamed_json_is_the_held_reports_text() {
        let directory = std::env::temp_dir().join(format!("railmodal-json-series-{}", std::process::id()));
        std::fs::create_dir_all(&directory).expect("scratch folder");
        for (stem, scenario, contact, absolute) in [
            ("wagon-B", "wedges-III", ContactMode::OneSided, false),
            ("wagon-damped", "wedges-I", ContactMode::Linear, true),
        ] {
            let model = catalogue::model(stem);
            let scenario = catalogue::scenario(scenario, &model);
            let request = RespondRequest {
                outputs: vec!["all".to_owned()],
                contact,
                at: None,
                extremes: false,
                absolute,
                wheel_contact: true,
                plot: None,
            };
            let held = RespondReport::new(&model, &scenario, &request).expect("held");
            let expected = serde_json::to_string(&held).expect("JSON") + "\n";
            for budget in [usize::MAX, 1, 3 << 20] {
                let mut columns = JsonColumns::new(&directory, budget);
                let summary =
                    RespondReport::stream(&model, &scenario, &request, &mut columns).expect("streamed");
                let spilled = columns.spill.is_some();
                assert_eq!(spilled, budget != usize::MAX, "{stem}, budget {budget}");
                let mut text = Vec::new();
                columns.finish(&summary, &mut text).expect("finished");
                assert!(text == expected.as_bytes(), "{stem}, budget {budget}: the texts differ");
            }
        }
        let left: Vec<_> = std::fs::read_dir(&directory).expect("list").collect();
        assert!(left.is_empty(), "spill files left behind: {left:?}");
        std::fs::remove_dir(&directory).expect("clean up");
    }
}
