//! Resource limits of a run and bounded reads of input files (imports nothing of the crate).
//!
//! Every input a user can name (scenario files, gravity fields, ephemerides, comparison CSVs,
//! FMU states) is read through [`read_regular_file`]: only regular files (never a FIFO, a
//! device such as `/dev/zero`, or a directory), opened without blocking, and at most a stated
//! number of bytes. Work is bounded by the step and row limits below, checked before a run
//! starts (scenario validation) and per `fmi2DoStep`, each failing with an error that names the
//! limit instead of running for hours or exhausting memory.

use std::io::Read;
use std::path::Path;

/// Largest data file (gravity field, ephemeris, comparison CSV) read, bytes. The largest
/// field in use, a 360×360 ICGEM file, is ~6.5 MB; EGM2008 to degree 2190 is ~240 MB.
pub const MAX_DATA_FILE_BYTES: u64 = 512 << 20;
/// Largest scenario file read, bytes (the case files are 1–3 kB).
pub const MAX_SCENARIO_FILE_BYTES: u64 = 1 << 20;
/// Smallest integration step (RK4 step or adaptive maximum step), s. Below it RK4 on these
/// dynamics is dominated by rounding (at 1/32 s the 8-h truncation error is already 4.5e-6 m)
/// and a run of hours would need billions of steps.
pub const MIN_STEP_S: f64 = 1e-4;
/// Smallest output interval, s (also at least one RK4 step).
pub const MIN_OUTPUT_INTERVAL_S: f64 = 1e-4;
/// Most integration steps of one run (RK4: duration / step; adaptive: accepted steps).
/// 1e8 steps are 36 days at the NESC step of 1/32 s: 30 s of case 2, 3.3 min of FULL.
pub const MAX_STEPS_PER_RUN: u64 = 100_000_000;
/// Most integration steps one `fmi2DoStep` may take (3.6 days at 1/32 s, ~20 s of FULL).
pub const MAX_STEPS_PER_DO_STEP: u64 = 10_000_000;
/// Most output rows of one run (~8 GB of CSV).
pub const MAX_OUTPUT_ROWS: u64 = 10_000_000;

/// Why an input file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("{0}")]
    Io(#[from] std::io::Error),
    #[error("not a regular file ({0}): only regular files are read")]
    NotRegular(&'static str),
    #[error("larger than the limit of {limit} bytes")]
    TooLarge { limit: u64 },
}

/// What kind of file a metadata describes, for the error message.
fn kind_of(ft: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if ft.is_dir() {
        "a directory"
    } else if ft.is_fifo() {
        "a FIFO"
    } else if ft.is_char_device() {
        "a character device"
    } else if ft.is_block_device() {
        "a block device"
    } else if ft.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// Reads a regular file of at most `max_bytes`. The file is opened non-blocking (a FIFO cannot
/// block the open) and its type is checked on the open descriptor (no race with a rename).
pub fn read_regular_file(path: &Path, max_bytes: u64) -> Result<Vec<u8>, ReadError> {
    use std::os::unix::fs::OpenOptionsExt;
    let f = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)?;
    let meta = f.metadata()?;
    if !meta.file_type().is_file() {
        return Err(ReadError::NotRegular(kind_of(&meta.file_type())));
    }
    if meta.len() > max_bytes {
        return Err(ReadError::TooLarge { limit: max_bytes });
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // A file growing while it is read still stops at the limit.
    f.take(max_bytes + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(ReadError::TooLarge { limit: max_bytes });
    }
    Ok(bytes)
}

/// [`read_regular_file`] as UTF-8 text.
pub fn read_regular_text(path: &Path, max_bytes: u64) -> Result<String, ReadError> {
    let bytes = read_regular_file(path, max_bytes)?;
    String::from_utf8(bytes).map_err(|e| {
        ReadError::Io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        ))
    })
}

/// Files parsed once per process: the last few parsed values, each under its path and the
/// exact bytes it was parsed from. A Monte Carlo campaign builds an FMU instance per run, and
/// each would otherwise parse the same gravity field and ephemeris again (GGM05C: about 170 M
/// instructions; the ephemeris' checksum over 2.9 MB: about 12 M cycles). The caller still
/// reads the file every time, so an edit between runs is parsed afresh, never served stale;
/// failures are not kept.
/// `C` is the contents as read (`String` for text, `Vec<u8>` for binary files).
pub struct ParsedOnce<C, T> {
    kept: std::sync::Mutex<Vec<Parsed<C, T>>>,
}

/// A kept value: the path it was read from, the contents, the value.
type Parsed<C, T> = (String, C, std::sync::Arc<T>);

impl<C: PartialEq, T> ParsedOnce<C, T> {
    /// Values kept (a campaign mixing a few files; GGM05C is 7 MB of text).
    const KEPT: usize = 4;

    pub const fn new() -> Self {
        Self {
            kept: std::sync::Mutex::new(Vec::new()),
        }
    }

    /// The value parsed from `contents` read from `name`: the kept one if both match, else
    /// `parse(&contents)` (outside the lock, so other threads' runs go on), kept on success.
    pub fn get_or_parse<E>(
        &self,
        name: &str,
        contents: C,
        parse: impl FnOnce(&C) -> Result<T, E>,
    ) -> Result<std::sync::Arc<T>, E> {
        // A panic elsewhere while the lock was held leaves the list itself valid.
        let lock = || self.kept.lock().unwrap_or_else(|p| p.into_inner());
        if let Some((_, _, v)) = lock().iter().find(|(n, c, _)| n == name && *c == contents) {
            return Ok(std::sync::Arc::clone(v));
        }
        let v = std::sync::Arc::new(parse(&contents)?);
        let mut kept = lock();
        kept.retain(|(n, _, _)| n != name);
        if kept.len() >= Self::KEPT {
            kept.remove(0);
        }
        kept.push((name.to_string(), contents, std::sync::Arc::clone(&v)));
        Ok(v)
    }
}

impl<C: PartialEq, T> Default for ParsedOnce<C, T> {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_fifos_and_directories_are_refused_without_blocking() {
        let e = read_regular_file(Path::new("/dev/zero"), 10).unwrap_err();
        assert!(e.to_string().contains("a character device"), "{e}");
        let e = read_regular_file(Path::new("/tmp"), 10).unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
        let dir = std::env::temp_dir().join(format!("sixdof-limits-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("fifo");
        let _ = std::fs::remove_file(&fifo);
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        // Without O_NONBLOCK this open would wait for a writer forever.
        let e = read_regular_file(&fifo, 10).unwrap_err();
        assert!(e.to_string().contains("a FIFO"), "{e}");
        let big = dir.join("big");
        std::fs::write(&big, vec![b'x'; 11]).unwrap();
        let e = read_regular_file(&big, 10).unwrap_err();
        assert!(e.to_string().contains("limit of 10 bytes"), "{e}");
        assert_eq!(read_regular_file(&big, 11).unwrap().len(), 11);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
