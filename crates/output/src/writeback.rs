//! A large output's pages sent to the disk while the run goes on.
//!
//! Every output file is synced before it is renamed into place, and for a
//! file of tens of megabytes that final sync was a third of the command's
//! time: the kernel had kept every page in memory and began writing them
//! only when asked. [`Writeback`] asks along the way, from a thread of its
//! own, so that the disk's work overlaps the computing and the final sync
//! waits only for the last few megabytes.

use std::fs::File;
use std::io::{self, Seek, SeekFrom, Write};
use std::sync::mpsc::{Receiver, SyncSender, channel, sync_channel};
use std::thread::JoinHandle;

/// A file being written, whose written pages a thread of its own syncs
/// (`File::sync_data`) after every few megabytes. The thread is started by
/// the first few megabytes, so a small output never starts one.
pub(crate) struct Writeback {
    file: File,
    /// Whether to sync along the way: a file of our own, not a device or a
    /// FIFO, and the thread could be started.
    along: bool,
    /// Bytes written since the last wake-up.
    pending: usize,
    syncer: Option<Syncer>,
}

/// The syncing thread: woken through a channel of one slot (a wake-up
/// while one is already waiting adds nothing, since a sync covers every
/// page written before it), ended by dropping the sender. It returns the
/// first error a sync met: on Linux a write-back error is reported once
/// per open file, and the thread's handle shares the file's, so the final
/// sync would not see it again.
struct Syncer {
    wake: SyncSender<()>,
    thread: JoinHandle<io::Result<()>>,
}

impl Writeback {
    /// Bytes between syncs, and the most one `write` passes on, so that an
    /// output written in one piece is synced along the way too.
    const STRIDE: usize = 4 << 20;

    /// `along`: sync as the file grows (a regular file we created).
    pub(crate) fn new(file: File, along: bool) -> Self {
        Writeback { file, along, pending: 0, syncer: None }
    }

    pub(crate) fn file(&self) -> &File {
        &self.file
    }

    /// Ends the syncing thread, after the sync it may be in, with the
    /// first error it met.
    pub(crate) fn stop_syncing(&mut self) -> io::Result<()> {
        match self.syncer.take() {
            Some(Syncer { wake, thread }) => {
                drop(wake);
                thread.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))
            }
            None => Ok(()),
        }
    }

    fn written(&mut self, count: usize) {
        self.pending += count;
        if !self.along || self.pending < Self::STRIDE {
            return;
        }
        self.pending = 0;
        if self.syncer.is_none() {
            self.syncer = self.start();
            // Without the thread the final sync does it all, as before.
            self.along = self.syncer.is_some();
        }
        if let Some(syncer) = &self.syncer {
            // Full: a sync is already due, and it covers these pages.
            let _ = syncer.wake.try_send(());
        }
    }

    fn start(&self) -> Option<Syncer> {
        let file = self.file.try_clone().ok()?;
        let (wake, woken) = sync_channel::<()>(1);
        let thread = std::thread::Builder::new()
            .name("writeback".to_owned())
            // It calls one function in a loop.
            .stack_size(64 << 10)
            .spawn(move || {
                let mut first_error = Ok(());
                for () in woken {
                    if let Err(error) = file.sync_data()
                        && first_error.is_ok()
                    {
                        first_error = Err(error);
                    }
                }
                first_error
            })
            .ok()?;
        Some(Syncer { wake, thread })
    }
}

impl Write for Writeback {
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        let count = self.file.write(&bytes[..bytes.len().min(Self::STRIDE)])?;
        self.written(count);
        Ok(count)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }
}

impl Seek for Writeback {
    fn seek(&mut self, position: SeekFrom) -> io::Result<u64> {
        self.file.seek(position)
    }
}

/// Buffers handed to a thread that writes them in order ([`write_behind`]),
/// so that the write calls (the kernel's copy into its page cache, a sixth
/// of a large CSV's time) overlap the computing of the next buffer.
/// Written buffers come back for reuse: nothing is copied.
#[derive(Debug)]
pub struct Behind {
    to_writer: SyncSender<Vec<u8>>,
    returned: Receiver<Vec<u8>>,
}

/// The writing thread has stopped on an error, which [`write_behind`]
/// returns.
#[derive(Debug)]
pub struct Stopped;

impl Behind {
    /// An empty buffer: one the thread has written, if there is one.
    pub fn buffer(&self) -> Vec<u8> {
        let mut buffer = self.returned.try_recv().unwrap_or_default();
        buffer.clear();
        buffer
    }

    /// Hands `bytes` to the thread (waiting while two are queued).
    pub fn send(&self, bytes: Vec<u8>) -> Result<(), Stopped> {
        self.to_writer.send(bytes).map_err(|_| Stopped)
    }
}

/// Runs `produce` with a [`Behind`] whose buffers a thread writes into
/// `out`, in order; returns what `produce` returned and the first error of
/// a write (the writing stops there, and `produce`'s next
/// [`Behind::send`] says so).
pub fn write_behind<W: Write + Send, T>(
    out: &mut W,
    produce: impl FnOnce(&Behind) -> T,
) -> (T, io::Result<()>) {
    std::thread::scope(|scope| {
        // Two queued: the thread always has the next while one is filled.
        let (to_writer, queued) = sync_channel::<Vec<u8>>(2);
        let (to_producer, returned) = channel::<Vec<u8>>();
        let writer = scope.spawn(move || -> io::Result<()> {
            for bytes in queued {
                out.write_all(&bytes)?;
                let _ = to_producer.send(bytes);
            }
            out.flush()
        });
        let behind = Behind { to_writer, returned };
        let produced = produce(&behind);
        // The queue's end: the thread writes what is queued and returns.
        drop(behind);
        (produced, writer.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bytes arrive as written, in pieces and in one, with seeks, and
    /// the thread that syncs along the way is started past a stride and
    /// stopped cleanly.
    #[test]
    fn a_file_synced_along_the_way_holds_what_was_written() {
        let directory = std::env::temp_dir().join(format!("railmodal-writeback-{}", std::process::id()));
        std::fs::create_dir_all(&directory).expect("a scratch folder");
        let path = directory.join("out.bin");
        let mut out = Writeback::new(File::create(&path).expect("created"), true);
        let pattern: Vec<u8> = (0..3 * Writeback::STRIDE + 12_345).map(|i| (i % 251) as u8).collect();
        out.write_all(&pattern[..1000]).expect("a piece");
        assert!(out.syncer.is_none(), "no thread for a small output");
        out.write_all(&pattern[1000..]).expect("the rest in one");
        assert!(out.syncer.is_some(), "a thread past a stride");
        out.seek(SeekFrom::Start(7)).expect("seek");
        out.write_all(b"railmodal").expect("over the start");
        out.stop_syncing().expect("the syncs succeeded");
        out.file().sync_all().expect("synced");
        let mut expected = pattern;
        expected[7..16].copy_from_slice(b"railmodal");
        assert!(std::fs::read(&path).expect("read back") == expected, "the bytes as written");
        std::fs::remove_dir_all(&directory).expect("cleaned");
    }

    /// Buffers written behind arrive in order, whole, reused as they come
    /// back; a write that fails stops the thread, the producer's next
    /// send says so, and the error is returned.
    #[test]
    fn buffers_written_behind_arrive_in_order_and_a_failure_is_returned() {
        let mut out = Vec::new();
        let ((), written) = write_behind(&mut out, |behind| {
            for k in 0..50u8 {
                let mut buffer = behind.buffer();
                buffer.extend(std::iter::repeat_n(k, 1000 + usize::from(k)));
                behind.send(buffer).expect("the thread writes");
            }
        });
        written.expect("written");
        let expected: Vec<u8> =
            (0..50u8).flat_map(|k| std::iter::repeat_n(k, 1000 + usize::from(k))).collect();
        assert!(out == expected, "{} bytes, {} expected", out.len(), expected.len());

        /// Takes 3000 bytes, then fails.
        struct Full(usize);
        impl Write for Full {
            fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
                if self.0 >= 3000 {
                    return Err(io::Error::new(io::ErrorKind::StorageFull, "no space left"));
                }
                self.0 += bytes.len();
                Ok(bytes.len())
            }
            fn flush(&mut self) -> io::Result<()> {
                Ok(())
            }
        }
        let (stopped, written) = write_behind(&mut Full(0), |behind| {
            (0..1000).map(|_| behind.send(vec![0; 1000])).find_map(Result::err)
        });
        assert!(stopped.is_some(), "the producer was told the writing stopped");
        assert_eq!(written.expect_err("the failure").kind(), io::ErrorKind::StorageFull);
    }
}
