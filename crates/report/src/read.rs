//! The one rule by which both front ends read an input file.

use std::io::Read as _;
use std::path::Path;

/// The bytes of `path`, refused past `limit` bytes (a file larger than
/// railmodal reads, or a device that never ends, such as `/dev/zero`) after
/// reading at most one byte more; the limits are
/// [`railmodal_model::MAX_FILE_BYTES`] and
/// [`railmodal_model::MAX_DATA_FILE_BYTES`]. The refusal is an
/// [`std::io::ErrorKind::InvalidData`] error saying so.
pub fn read_bounded(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)?.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "it is larger than {} MiB, the most railmodal reads for a file of this kind \
                 (docs/format.md, \"Limits\")",
                limit >> 20
            ),
        ));
    }
    Ok(bytes)
}
