//! A file of fixed-size records: written in order, then read back by
//! position (the operability rows of a sweep, so memory does not grow with
//! the number of cases).

use super::*;

/// Fixed-size records in a temporary file: written in order, then read back
/// by position.
#[derive(Debug)]
pub(crate) struct Spill {
    pub(crate) path: PathBuf,
    pub(crate) writer: Option<BufWriter<File>>,
    pub(crate) reader: Option<File>,
    pub(crate) record: usize,
}

impl Spill {
    pub(crate) fn io(&self, source: std::io::Error) -> Error {
        Error::Io {
            path: self.path.clone(),
            source,
        }
    }

    /// A new file of records of `record` bytes.
    pub(crate) fn create(path: &Path, record: usize) -> Result<Self> {
        let file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create_new(true)
            .open(path)
            .map_err(|source| Error::Io {
                path: path.to_owned(),
                source,
            })?;
        Ok(Self {
            path: path.to_owned(),
            writer: Some(BufWriter::with_capacity(1 << 16, file)),
            reader: None,
            record,
        })
    }

    /// Appends one record.
    pub(crate) fn push(&mut self, bytes: &[u8]) -> Result<()> {
        debug_assert_eq!(bytes.len(), self.record);
        let res = match self.writer.as_mut() {
            Some(w) => w.write_all(bytes),
            None => return Err(Error::Internal("spill written after reading".into())),
        };
        res.map_err(|e| self.io(e))
    }

    /// Ends the writing: from now on records can be read.
    pub(crate) fn finish_writing(&mut self) -> Result<()> {
        if let Some(w) = self.writer.take() {
            let file = w.into_inner().map_err(|e| self.io(e.into_error()))?;
            self.reader = Some(file);
        }
        Ok(())
    }

    /// Reads `buf.len() / record` records from record `first` on.
    pub(crate) fn read(&mut self, first: usize, buf: &mut [u8]) -> Result<()> {
        let offset = (first as u64) * (self.record as u64);
        let res = match self.reader.as_mut() {
            Some(f) => f
                .seek(SeekFrom::Start(offset))
                .and_then(|_| f.read_exact(buf)),
            None => return Err(Error::Internal("spill read before it was written".into())),
        };
        res.map_err(|e| self.io(e))
    }

    /// Closes and deletes the file.
    pub(crate) fn remove(mut self) -> Result<()> {
        self.writer = None;
        self.reader = None;
        std::fs::remove_file(&self.path).map_err(|e| self.io(e))
    }
}
