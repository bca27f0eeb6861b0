//! Reading input files with a size limit.
//!
//! Every file reader of the crate (motion files, RAO CSV, WAMIT numeric
//! files, Capytaine NetCDF and CSV, scatter diagrams) reads through this
//! module, so that a wrong path (`/dev/zero`, a multi-gigabyte log, a disk
//! image) is refused with the file's size and the limit named instead of
//! being read until memory runs out.
//!
//! The rule:
//! - a regular file larger than the limit is refused **before reading**, from
//!   its size in the file system ([`Error::InputTooLarge`] with the size);
//! - a character or block device (`/dev/zero`, `/dev/sda`, a terminal) is
//!   refused before reading ([`Error::NotARegularFile`]): a device has no
//!   size and may never end;
//! - a pipe or socket (`/dev/stdin` fed by a pipe, `<(...)` process
//!   substitution) is read up to the limit, and refused as soon as more
//!   bytes arrive ([`Error::InputTooLarge`], size unknown);
//! - a directory or a missing file is an [`Error::Io`] naming the path.
//!
//! The limit is [`DEFAULT_SIZE_LIMIT`] (1 GiB: the largest legitimate inputs,
//! long motion records at high sampling rates and panel-code databases, are
//! tens of megabytes) unless the program changes it with
//! [`set_size_limit`] (process-wide; e.g. from a command-line option), or a
//! caller passes its own to [`read_text_limited`] / [`read_bytes_limited`].

use crate::error::{Error, Result};
use std::io::Read as _;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

/// Default largest input file the readers accept: 1 GiB (2^30 bytes).
pub const DEFAULT_SIZE_LIMIT: u64 = 1 << 30;

static SIZE_LIMIT: AtomicU64 = AtomicU64::new(DEFAULT_SIZE_LIMIT);

/// The size limit (bytes) the crate's file readers apply: [`DEFAULT_SIZE_LIMIT`]
/// unless [`set_size_limit`] changed it.
pub fn size_limit() -> u64 {
    SIZE_LIMIT.load(Ordering::Relaxed)
}

/// Change the size limit (bytes) of every file reader of the crate, for the
/// whole process (a program sets it once, at start-up, from its options).
/// A limit of 0 is taken as 1 byte.
pub fn set_size_limit(bytes: u64) {
    SIZE_LIMIT.store(bytes.max(1), Ordering::Relaxed);
}

/// Read a file's bytes, refusing it (before reading where the size is known)
/// when it is larger than `limit` bytes or is a device (module docs).
pub fn read_bytes_limited(path: &Path, limit: u64) -> Result<Vec<u8>> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let meta = file.metadata().map_err(|e| Error::io(path, e))?;
    let kind = meta.file_type();
    if kind.is_dir() {
        return Err(Error::io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "is a directory, expected a file",
            ),
        ));
    }
    if let Some(device) = device_kind(&kind) {
        return Err(Error::NotARegularFile {
            path: path.to_path_buf(),
            kind: device.to_string(),
        });
    }
    if kind.is_file() && meta.len() > limit {
        return Err(Error::InputTooLarge {
            path: path.to_path_buf(),
            size: Some(meta.len()),
            limit,
        });
    }
    let capacity = if kind.is_file() { meta.len() } else { 0 };
    let mut bytes = Vec::with_capacity(usize::try_from(capacity).unwrap_or(0));
    // One byte more than the limit tells a stream that is too long (or a
    // regular file that grew since its size was read).
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(Error::InputTooLarge {
            path: path.to_path_buf(),
            size: None,
            limit,
        });
    }
    Ok(bytes)
}

/// [`read_bytes_limited`] with the crate's limit ([`size_limit`]).
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    read_bytes_limited(path, size_limit())
}

/// Read a UTF-8 text file, refused like [`read_bytes_limited`] when larger
/// than `limit` bytes. Text that is not UTF-8 is an [`Error::Parse`] at the
/// line of the first bad byte. A leading byte-order mark is kept (parsers
/// strip it).
pub fn read_text_limited(path: &Path, limit: u64) -> Result<String> {
    let bytes = read_bytes_limited(path, limit)?;
    String::from_utf8(bytes).map_err(|e| {
        let before = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        Error::parse(
            path,
            line,
            "not UTF-8 text (expected a plain-text file; is this a binary or a spreadsheet?)",
        )
    })
}

/// [`read_text_limited`] with the crate's limit ([`size_limit`]).
pub fn read_text(path: &Path) -> Result<String> {
    read_text_limited(path, size_limit())
}

#[cfg(unix)]
fn device_kind(kind: &std::fs::FileType) -> Option<&'static str> {
    use std::os::unix::fs::FileTypeExt as _;
    if kind.is_char_device() {
        Some("a character device")
    } else if kind.is_block_device() {
        Some("a block device")
    } else {
        None
    }
}

#[cfg(not(unix))]
fn device_kind(_kind: &std::fs::FileType) -> Option<&'static str> {
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_over_the_limit_is_refused_up_front_with_size_and_limit() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("big.txt");
        std::fs::write(&p, "0123456789\n").unwrap();
        let e = read_text_limited(&p, 10).unwrap_err();
        assert!(
            matches!(
                &e,
                Error::InputTooLarge {
                    size: Some(11),
                    limit: 10,
                    ..
                }
            ),
            "{e:?}"
        );
        let m = e.to_string();
        assert!(
            m.contains("big.txt") && m.contains("11 bytes") && m.contains("limit of 10 bytes"),
            "{m}"
        );
        assert_eq!(read_text_limited(&p, 11).unwrap(), "0123456789\n");
        // A sparse file just over the default limit: refused from its size
        // alone (nothing is read; the file takes no disk space).
        let huge = dir.path().join("huge.csv");
        let f = std::fs::File::create(&huge).unwrap();
        f.set_len(DEFAULT_SIZE_LIMIT + 1).unwrap();
        let e = read_text_limited(&huge, DEFAULT_SIZE_LIMIT).unwrap_err();
        assert!(
            matches!(&e, Error::InputTooLarge { size: Some(s), .. } if *s == DEFAULT_SIZE_LIMIT + 1),
            "{e:?}"
        );
        assert!(e.to_string().contains("1073741825 bytes (1.00 GiB)"), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn devices_are_refused_without_reading() {
        let e = read_text(Path::new("/dev/zero")).unwrap_err();
        assert!(matches!(&e, Error::NotARegularFile { .. }), "{e:?}");
        let m = e.to_string();
        assert!(
            m.contains("/dev/zero") && m.contains("character device"),
            "{m}"
        );
    }

    /// A pipe has no size: read up to the limit, refused when more comes.
    #[cfg(unix)]
    #[test]
    fn a_pipe_is_read_up_to_the_limit() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if !made.is_ok_and(|s| s.success()) {
            return; // no mkfifo on this system
        }
        let feed = |text: &'static str| {
            let f = fifo.clone();
            std::thread::spawn(move || {
                use std::io::Write as _;
                let mut w = std::fs::OpenOptions::new().write(true).open(f).unwrap();
                // The reader may stop early: a broken pipe is fine.
                let _ = w.write_all(text.as_bytes());
            })
        };
        let writer = feed("0123456789abcdef");
        let e = read_text_limited(&fifo, 10).unwrap_err();
        assert!(
            matches!(
                &e,
                Error::InputTooLarge {
                    size: None,
                    limit: 10,
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(e.to_string().contains("the stream is more than"), "{e}");
        writer.join().unwrap();
        let writer = feed("short\n");
        assert_eq!(read_text_limited(&fifo, 10).unwrap(), "short\n");
        writer.join().unwrap();
    }

    #[test]
    fn directories_missing_files_and_bad_utf8() {
        let dir = tempfile::tempdir().unwrap();
        assert!(matches!(read_text(dir.path()), Err(Error::Io { .. })));
        assert!(matches!(
            read_text(&dir.path().join("missing")),
            Err(Error::Io { .. })
        ));
        let p = dir.path().join("bin");
        std::fs::write(&p, b"a\nb\n\xff\n").unwrap();
        assert!(matches!(read_text(&p), Err(Error::Parse { line: 3, .. })));
        assert_eq!(size_limit(), DEFAULT_SIZE_LIMIT);
    }
}
