//! NumPy `.npz` files: a zip archive (stored, no compression: the values
//! are already as dense as doubles get) of one `.npy` array per column,
//! readable by `numpy.load` with nothing else installed, and a
//! `metadata.json` member (`numpy.load(...)["metadata.json"]` gives its
//! bytes) with units and names.
//!
//! The `.npy` format (version 1.0): the magic `\x93NUMPY`, the version,
//! a little-endian u16 header length, then a Python dict literal padded
//! with spaces to a multiple of 64 bytes and ended by a newline, then the
//! data — here float64, little-endian, C order, one dimension.
//!
//! [`NpzWriter`] writes the archive as the rows of a response arrive, a
//! block at a time: every column's length is known before the first row,
//! so every member's place in the file is too, and each block's slice of
//! each column is written at its place (a seekable destination: a file, or
//! memory). Memory is a buffer per column, whatever the record's length;
//! an archive of 4 GiB or more uses the ZIP64 records.

use std::io::{Seek, SeekFrom, Write};

use crate::OutputError;

/// A column's values are written once this many are waiting (64 KiB):
/// few writes, and a small buffer per column.
const PENDING: usize = 1 << 13;

/// Above this, a size or an offset needs the ZIP64 records.
const ZIP32_LIMIT: u64 = 0xFFFF_FFFF;

/// General-purpose flag: names are UTF-8 (a channel may be named `ψ-1`).
const UTF8_NAMES: u16 = 1 << 11;

/// The `.npy` header of a one-dimensional float64 array of `rows` values,
/// padded so that the data starts on a 64-byte boundary.
fn npy_header(rows: u64) -> Vec<u8> {
    let dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows},), }}");
    // Magic (6) + version (2) + length (2) + dict + padding + newline.
    let unpadded = 10 + dict.len() + 1;
    let header_length = dict.len() + 1 + (64 - unpadded % 64) % 64;
    let mut out = Vec::with_capacity(10 + header_length);
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header_length as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out.resize(10 + header_length - 1, b' ');
    out.push(b'\n');
    out
}

/// One member of the archive.
struct Member {
    name: String,
    /// Where its local header starts.
    offset: u64,
    /// Its content's size (the `.npy` header and the values).
    size: u64,
    /// Bytes of its content written so far.
    written: u64,
    crc: crc32fast::Hasher,
    /// Values waiting to be written: kept as numbers, so that a block's
    /// column is one copy in and its bytes one view out.
    pending: Vec<f64>,
}

impl Member {
    /// The local header's length: the fixed part, the name, and a ZIP64
    /// extra field where the size needs one.
    fn local_header_length(name: &str, size: u64) -> u64 {
        30 + name.len() as u64 + if size >= ZIP32_LIMIT { 20 } else { 0 }
    }

    fn data_offset(&self) -> u64 {
        self.offset + Self::local_header_length(&self.name, self.size)
    }
}

/// An `.npz` of float64 columns of one length, written as their rows
/// arrive ([`NpzWriter::rows`]), then `metadata.json` ([`NpzWriter::finish`]).
pub struct NpzWriter<W: Write + Seek> {
    out: W,
    rows: u64,
    rows_written: u64,
    members: Vec<Member>,
    /// Where the metadata member starts: after every column.
    end_of_columns: u64,
}

impl<W: Write + Seek> std::fmt::Debug for NpzWriter<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NpzWriter")
            .field("columns", &self.members.len())
            .field("rows", &self.rows)
            .field("rows_written", &self.rows_written)
            .finish_non_exhaustive()
    }
}

impl<W: Write + Seek> NpzWriter<W> {
    /// An archive of the columns `names` (each stored as `NAME.npy`), of
    /// `rows` values each, written into `out` from its start. A name longer
    /// than a zip member's name may be (65 535 bytes with `.npy`) is an
    /// `InvalidInput` error: a model file may name a body with a megabyte.
    pub fn new<'a>(out: W, names: impl IntoIterator<Item = &'a str>, rows: usize) -> std::io::Result<Self> {
        let rows = rows as u64;
        let header = npy_header(rows);
        let size = header.len() as u64 + 8 * rows;
        let mut offset = 0;
        let members = names
            .into_iter()
            .map(|name| {
                let name = format!("{name}.npy");
                if name.len() > usize::from(u16::MAX) {
                    return Err(std::io::Error::new(
                        std::io::ErrorKind::InvalidInput,
                        format!(
                            "a channel's name of {} bytes is longer than a zip member's name may be (65 535 with `.npy`)",
                            name.len()
                        ),
                    ));
                }
                let member = Member {
                    offset,
                    size,
                    written: 0,
                    crc: crc32fast::Hasher::new(),
                    pending: Vec::with_capacity(PENDING),
                    name,
                };
                offset = member.data_offset() + size;
                Ok(member)
            })
            .collect::<std::io::Result<Vec<Member>>>()?;
        let mut writer = NpzWriter { out, rows, rows_written: 0, members, end_of_columns: offset };
        // Every member's `.npy` header at the start of its content.
        for member in &mut writer.members {
            writer.out.seek(SeekFrom::Start(member.data_offset()))?;
            writer.out.write_all(&header)?;
            member.crc.update(&header);
            member.written = header.len() as u64;
        }
        Ok(writer)
    }

    /// The number of rows the archive is laid out for.
    pub fn rows_laid_out(&self) -> usize {
        self.rows as usize
    }

    /// The next `count` rows of every column: `column(c)` is column c's
    /// values in this block.
    ///
    /// # Panics
    /// If a column's block is not `count` long, or the rows would be more
    /// than the archive was laid out for.
    pub fn rows<'c>(&mut self, count: usize, column: impl Fn(usize) -> &'c [f64]) -> std::io::Result<()> {
        assert!(self.rows_written + count as u64 <= self.rows, "more rows than the archive was laid out for");
        for c in 0..self.members.len() {
            let values = column(c);
            assert_eq!(values.len(), count, "every column's block has the block's rows");
            let member = &mut self.members[c];
            member.pending.extend_from_slice(values);
            if member.pending.len() >= PENDING {
                Self::flush_member(&mut self.out, member)?;
            }
        }
        self.rows_written += count as u64;
        Ok(())
    }

    fn flush_member(out: &mut W, member: &mut Member) -> std::io::Result<()> {
        if member.pending.is_empty() {
            return Ok(());
        }
        let bytes = little_endian(&member.pending);
        out.seek(SeekFrom::Start(member.data_offset() + member.written))?;
        out.write_all(&bytes)?;
        member.crc.update(&bytes);
        member.written += bytes.len() as u64;
        member.pending.clear();
        Ok(())
    }

    /// Completes the archive: the columns' headers (their CRCs are known
    /// now), `metadata.json`, and the central directory. Returns the
    /// destination.
    pub fn finish(mut self, metadata: &str) -> std::io::Result<W> {
        assert_eq!(self.rows_written, self.rows, "fewer rows than the archive was laid out for");
        let mut directory = Vec::new();
        for member in &mut self.members {
            Self::flush_member(&mut self.out, member)?;
            assert_eq!(member.written, member.size);
            let crc = std::mem::take(&mut member.crc).finalize();
            self.out.seek(SeekFrom::Start(member.offset))?;
            self.out.write_all(&local_header(&member.name, crc, member.size))?;
            directory.extend(central_header(&member.name, crc, member.size, member.offset));
        }
        let metadata = metadata.as_bytes();
        let crc = crc32fast::hash(metadata);
        let size = metadata.len() as u64;
        self.out.seek(SeekFrom::Start(self.end_of_columns))?;
        self.out.write_all(&local_header("metadata.json", crc, size))?;
        self.out.write_all(metadata)?;
        directory.extend(central_header("metadata.json", crc, size, self.end_of_columns));
        let directory_offset =
            self.end_of_columns + Member::local_header_length("metadata.json", size) + size;
        self.out.write_all(&directory)?;
        let entries = self.members.len() as u64 + 1;
        self.out.write_all(&end_of_directory(entries, directory.len() as u64, directory_offset))?;
        self.out.flush()?;
        Ok(self.out)
    }
}

/// What a failure to write the archive at `path` tells the user: a name
/// the archive cannot hold is the model's fault, not the file's; a pipe
/// cannot take an archive written out of order.
pub fn npz_error(path: &std::path::Path, error: &std::io::Error) -> OutputError {
    let path = path.to_owned();
    match error.kind() {
        std::io::ErrorKind::InvalidInput => OutputError::Unrepresentable {
            path,
            format: ".npz",
            reason: error.to_string(),
            help: "shorten the name in the model, or write CSV",
        },
        std::io::ErrorKind::NotSeekable => OutputError::Write {
            path,
            reason: "an .npz archive is written out of order: it needs a file, not a pipe".to_owned(),
        },
        _ => OutputError::Write { path, reason: railmodal_report::io_reason(error) },
    }
}

/// The values as `<f8` stores them: on a little-endian machine their own
/// bytes, viewed in place.
fn little_endian(values: &[f64]) -> std::borrow::Cow<'_, [u8]> {
    if cfg!(target_endian = "little") {
        std::borrow::Cow::Borrowed(bytemuck::cast_slice(values))
    } else {
        std::borrow::Cow::Owned(values.iter().flat_map(|value| value.to_le_bytes()).collect())
    }
}

/// The fields a member's local and central headers share, from the
/// version needed to the name's length: stored, UTF-8 name, dated
/// 1980-01-01 00:00, both sizes `size32` (0xFFFFFFFF where ZIP64 holds them).
fn shared_fields(out: &mut Vec<u8>, zip64: bool, crc: u32, size32: u32, name: &str) {
    out.extend_from_slice(&(if zip64 { 45u16 } else { 20 }).to_le_bytes()); // needed
    out.extend_from_slice(&UTF8_NAMES.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes()); // stored
    out.extend_from_slice(&0u16.to_le_bytes()); // 00:00:00
    out.extend_from_slice(&0x0021u16.to_le_bytes()); // 1980-01-01
    out.extend_from_slice(&crc.to_le_bytes());
    out.extend_from_slice(&size32.to_le_bytes());
    out.extend_from_slice(&size32.to_le_bytes());
    out.extend_from_slice(&(name.len() as u16).to_le_bytes());
}

/// A stored member's local header (ZIP64 sizes where it needs them).
fn local_header(name: &str, crc: u32, size: u64) -> Vec<u8> {
    let zip64 = size >= ZIP32_LIMIT;
    let mut out = Vec::with_capacity(Member::local_header_length(name, size) as usize);
    out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
    shared_fields(&mut out, zip64, crc, if zip64 { u32::MAX } else { size as u32 }, name);
    out.extend_from_slice(&(if zip64 { 20u16 } else { 0 }).to_le_bytes());
    out.extend_from_slice(name.as_bytes());
    if zip64 {
        out.extend_from_slice(&1u16.to_le_bytes());
        out.extend_from_slice(&16u16.to_le_bytes());
        out.extend_from_slice(&size.to_le_bytes());
        out.extend_from_slice(&size.to_le_bytes());
    }
    out
}

/// A stored member's central directory header: the ZIP64 extra field holds
/// the sizes and the offset that do not fit 32 bits, in that order.
fn central_header(name: &str, crc: u32, size: u64, offset: u64) -> Vec<u8> {
    let mut extra = Vec::new();
    let size32 = if size >= ZIP32_LIMIT {
        extra.extend_from_slice(&size.to_le_bytes());
        extra.extend_from_slice(&size.to_le_bytes());
        u32::MAX
    } else {
        size as u32
    };
    let offset32 = if offset >= ZIP32_LIMIT {
        extra.extend_from_slice(&offset.to_le_bytes());
        u32::MAX
    } else {
        offset as u32
    };
    let zip64 = !extra.is_empty();
    let mut out = Vec::with_capacity(46 + name.len() + 4 + extra.len());
    out.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
    out.extend_from_slice(&(if zip64 { 45u16 } else { 20 }).to_le_bytes()); // made by
    shared_fields(&mut out, zip64, crc, size32, name);
    out.extend_from_slice(&(if zip64 { 4 + extra.len() as u16 } else { 0 }).to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes()); // comment
    out.extend_from_slice(&0u16.to_le_bytes()); // disk
    out.extend_from_slice(&0u16.to_le_bytes()); // internal attributes
    out.extend_from_slice(&0u32.to_le_bytes()); // external attributes
    out.extend_from_slice(&offset32.to_le_bytes());
    out.extend_from_slice(name.as_bytes());
    if zip64 {
        out.extend_from_slice(&1u16.to_le_bytes());
        out.extend_from_slice(&(extra.len() as u16).to_le_bytes());
        out.extend_from_slice(&extra);
    }
    out
}

/// The end of the central directory, with the ZIP64 record and locator
/// before it where the count, size or offset does not fit.
fn end_of_directory(entries: u64, size: u64, offset: u64) -> Vec<u8> {
    let zip64 = entries >= 0xFFFF || size >= ZIP32_LIMIT || offset >= ZIP32_LIMIT;
    let mut out = Vec::new();
    if zip64 {
        let record = offset + size;
        out.extend_from_slice(&0x0606_4b50u32.to_le_bytes());
        out.extend_from_slice(&44u64.to_le_bytes());
        out.extend_from_slice(&45u16.to_le_bytes());
        out.extend_from_slice(&45u16.to_le_bytes());
        out.extend_from_slice(&0u32.to_le_bytes());
        out.extend_from_slice(&0u32.to_le_bytes());
        out.extend_from_slice(&entries.to_le_bytes());
        out.extend_from_slice(&entries.to_le_bytes());
        out.extend_from_slice(&size.to_le_bytes());
        out.extend_from_slice(&offset.to_le_bytes());
        out.extend_from_slice(&0x0706_4b50u32.to_le_bytes());
        out.extend_from_slice(&0u32.to_le_bytes());
        out.extend_from_slice(&record.to_le_bytes());
        out.extend_from_slice(&1u32.to_le_bytes());
    }
    let entries16 = if zip64 { u16::MAX } else { entries as u16 };
    out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out.extend_from_slice(&entries16.to_le_bytes());
    out.extend_from_slice(&entries16.to_le_bytes());
    out.extend_from_slice(&(if zip64 { u32::MAX } else { size as u32 }).to_le_bytes());
    out.extend_from_slice(&(if zip64 { u32::MAX } else { offset as u32 }).to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out
}

/// An `.npz` archive of the named float64 columns (of one length), `NAME.npy`
/// each, and `metadata.json`, built in memory.
pub fn npz<'a>(
    columns: impl IntoIterator<Item = (&'a str, &'a [f64])>,
    metadata: &str,
) -> Result<Vec<u8>, String> {
    let columns: Vec<(&str, &[f64])> = columns.into_iter().collect();
    let rows = columns.first().map_or(0, |(_, values)| values.len());
    assert!(columns.iter().all(|(_, values)| values.len() == rows), "columns of one length");
    let size: usize = columns.iter().map(|(name, _)| 8 * rows + 128 + 2 * name.len() + 100).sum();
    let buffer = std::io::Cursor::new(Vec::with_capacity(size + 2 * metadata.len() + 256));
    let mut writer = NpzWriter::new(buffer, columns.iter().map(|(name, _)| *name), rows)
        .map_err(|error| format!("cannot build the .npz archive: {error}"))?;
    let internal = |error: std::io::Error| format!("internal error building the .npz archive: {error}");
    for start in (0..rows).step_by(4096) {
        let count = (rows - start).min(4096);
        writer.rows(count, |c| &columns[c].1[start..start + count]).map_err(internal)?;
    }
    Ok(writer.finish(metadata).map_err(internal)?.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The header is what numpy writes for the same array, padded so the
    /// data starts on a 64-byte boundary.
    #[test]
    fn an_npy_header_is_numpys_and_aligns_the_data() {
        let header = npy_header(3);
        assert_eq!(header.len() % 64, 0);
        let length = u16::from_le_bytes([header[8], header[9]]) as usize;
        assert_eq!(10 + length, header.len());
        let text = std::str::from_utf8(&header[10..]).expect("ascii");
        assert!(text.starts_with("{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }"), "{text}");
        assert!(text.ends_with(" \n"));
    }

    /// Reads every member back with the `zip` crate (an independent
    /// reader, which checks each CRC): its name and bytes.
    fn members(bytes: Vec<u8>) -> Vec<(String, Vec<u8>)> {
        use std::io::Read as _;
        let mut archive = zip::ZipArchive::new(std::io::Cursor::new(bytes)).expect("a zip archive");
        (0..archive.len())
            .map(|index| {
                let mut member = archive.by_index(index).expect("member");
                let mut bytes = Vec::new();
                member.read_to_end(&mut bytes).expect("read, CRC checked");
                (member.name().expect("a UTF-8 name").into_owned(), bytes)
            })
            .collect()
    }

    fn values_of(npy: &[u8]) -> Vec<f64> {
        let length = u16::from_le_bytes([npy[8], npy[9]]) as usize;
        npy[10 + length..]
            .chunks_exact(8)
            .map(|chunk| f64::from_le_bytes(chunk.try_into().expect("8")))
            .collect()
    }

    /// Columns written a few rows at a time, across the per-column buffer's
    /// flushes, read back whole, in order, with UTF-8 names.
    #[test]
    fn columns_written_in_blocks_read_back_whole() {
        let rows = 20_000;
        let t: Vec<f64> = (0..rows).map(|i| i as f64 * 0.001).collect();
        let x: Vec<f64> = (0..rows).map(|i| (i as f64).sin()).collect();
        let mut writer =
            NpzWriter::new(std::io::Cursor::new(Vec::new()), ["t", "ψ-1.bounce"], rows).expect("short names");
        for start in (0..rows).step_by(777) {
            let count = (rows - start).min(777);
            writer.rows(count, |c| &[&t, &x][c][start..start + count]).expect("rows");
        }
        let bytes = writer.finish("{\"model\":\"m\"}").expect("finish").into_inner();
        let members = members(bytes);
        let names: Vec<&str> = members.iter().map(|(name, _)| name.as_str()).collect();
        assert_eq!(names, ["t.npy", "ψ-1.bounce.npy", "metadata.json"]);
        assert_eq!(values_of(&members[0].1), t);
        assert_eq!(values_of(&members[1].1), x);
        assert_eq!(members[2].1, b"{\"model\":\"m\"}");
    }

    /// The ZIP64 records, for a member, an offset and a directory beyond
    /// 4 GiB, laid out as the format says (read back by the `zip` crate,
    /// as numpy's `zipfile` reads them).
    #[test]
    fn records_beyond_four_gibibytes_use_zip64() {
        let big = 5 << 30;
        let local = local_header("a.npy", 7, big);
        assert_eq!(local.len() as u64, Member::local_header_length("a.npy", big));
        assert_eq!(&local[18..26], &[0xFF; 8], "32-bit sizes marked as in the extra field");
        assert_eq!(u64::from_le_bytes(local[local.len() - 8..].try_into().expect("8")), big);
        let central = central_header("a.npy", 7, big, big + 3);
        let extra = &central[46 + 5..];
        assert_eq!(&extra[..4], &[1, 0, 24, 0], "ZIP64 tag and the three 8-byte fields");
        assert_eq!(u64::from_le_bytes(extra[20..28].try_into().expect("8")), big + 3);
        let end = end_of_directory(70_000, 100, big);
        assert_eq!(end.len(), 56 + 20 + 22);
        assert_eq!(&end[..4], &0x0606_4b50u32.to_le_bytes());
        // A small archive has none of them.
        assert_eq!(end_of_directory(3, 100, 1000).len(), 22);
        assert_eq!(local_header("a.npy", 7, 10).len(), 35);
    }

    /// A name longer than a zip member's name may be is refused: cut to
    /// the header's 16 bits it would leave an archive no reader opens.
    #[test]
    fn a_name_too_long_for_a_zip_member_is_refused() {
        let long = "b".repeat(70_000);
        let refused = NpzWriter::new(std::io::Cursor::new(Vec::new()), [long.as_str()], 3);
        let Err(error) = refused else { panic!("accepted") };
        assert!(
            error.to_string().contains("70004 bytes is longer than a zip member's name may be"),
            "{error}"
        );
        let fits = "b".repeat(65_531);
        assert!(NpzWriter::new(std::io::Cursor::new(Vec::new()), [fits.as_str()], 3).is_ok());
    }

    /// An archive whose columns sit beyond 4 GiB cannot be written in a
    /// test, but one whose member count needs the ZIP64 end record can:
    /// 70 000 columns of one value.
    #[test]
    fn an_archive_of_more_than_65535_members_reads_back() {
        let names: Vec<String> = (0..70_000).map(|i| format!("c{i}")).collect();
        let mut writer =
            NpzWriter::new(std::io::Cursor::new(Vec::new()), names.iter().map(String::as_str), 1)
                .expect("short names");
        let values: Vec<f64> = (0..names.len()).map(|c| c as f64).collect();
        writer.rows(1, |c| &values[c..c + 1]).expect("rows");
        let members = members(writer.finish("{}").expect("finish").into_inner());
        assert_eq!(members.len(), 70_001);
        assert_eq!(values_of(&members[69_999].1), [69_999.0]);
    }
}
