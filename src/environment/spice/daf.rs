//! NAIF's Double precision Array File (DAF), the container of SPK and binary PCK kernels:
//! the file record, the summary-record chain and the arrays' words. Little-endian IEEE only.
//!
//! Layout (NAIF's DAF Required Reading; the facts in `docs/spice-kernels.md`): 1024-byte
//! records; addresses are 1-based 8-byte words. Record 1 holds the identification word
//! (`DAF/SPK `, `DAF/PCK `), ND and NI (the doubles and integers of one summary), the
//! internal name, FWARD/BWARD (first and last summary record), FREE, the binary format word
//! (`LTL-IEEE`) at byte 88 and the FTP validation string at byte 699. A summary record starts
//! with three doubles (next record, previous record, number of summaries) followed by the
//! summaries, each ND doubles and NI i32 padded to whole doubles; the record after it holds the
//! segment names.

use super::SpiceError;

const RECORD_BYTES: usize = 1024;
/// The FTP validation string: a file passed through a text-mode transfer fails it.
const FTP_STRING: &[u8] = b"FTPSTR:\r:\n:\r\n:\r\x00:\x81:\x10\xce:ENDFTP";
const FTP_OFFSET: usize = 699;

/// What a DAF holds, from its identification word.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DafKind {
    Spk,
    Pck,
}

impl DafKind {
    pub fn name(self) -> &'static str {
        match self {
            DafKind::Spk => "SPK",
            DafKind::Pck => "binary PCK",
        }
    }
}

/// One array summary: its ND doubles and NI integers, and its name.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    pub doubles: Vec<f64>,
    pub ints: Vec<i32>,
    pub name: String,
}

/// A parsed DAF: the identification, the summaries and the file's bytes.
#[derive(Debug, Clone)]
pub struct Daf {
    pub path: String,
    pub kind: DafKind,
    pub internal_name: String,
    pub summaries: Vec<Summary>,
    bytes: Vec<u8>,
}

fn u32_at(b: &[u8], off: usize) -> u32 {
    u32::from_le_bytes(b[off..off + 4].try_into().expect("4 bytes"))
}
fn i32_at(b: &[u8], off: usize) -> i32 {
    i32::from_le_bytes(b[off..off + 4].try_into().expect("4 bytes"))
}
fn f64_at(b: &[u8], off: usize) -> f64 {
    f64::from_le_bytes(b[off..off + 8].try_into().expect("8 bytes"))
}
fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b)
        .trim_end_matches([' ', '\0'])
        .to_string()
}

impl Daf {
    /// Reads and parses a DAF file; every error names the file.
    pub fn load(path: &std::path::Path) -> Result<Daf, SpiceError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| SpiceError::Io {
            path: name.clone(),
            source,
        })?;
        Self::from_bytes(bytes, &name)
    }

    /// Parses the bytes of a DAF file; `name` is used in error messages.
    pub fn from_bytes(bytes: Vec<u8>, name: &str) -> Result<Daf, SpiceError> {
        let path = name.to_string();
        let bad = |what: String| SpiceError::BadFile {
            path: path.clone(),
            what,
        };
        let id = &bytes[..bytes.len().min(8)];
        let kind = match id {
            b"DAF/SPK " => DafKind::Spk,
            b"DAF/PCK " => DafKind::Pck,
            _ if id.starts_with(b"DAF/") => {
                return Err(bad(format!(
                    "a DAF of type '{}', not an SPK or binary PCK",
                    text(id)
                )))
            }
            _ if id.starts_with(b"KPL/") => {
                return Err(bad(format!(
                    "a text kernel ('{}'), not an SPK or binary PCK (meta-kernels go in the kernel list's place, not inside it)",
                    text(id)
                )))
            }
            _ => {
                return Err(bad(format!(
                    "not a DAF file (identification word {:?}, expected 'DAF/SPK ' or 'DAF/PCK ')",
                    String::from_utf8_lossy(id)
                )))
            }
        };
        if bytes.len() < RECORD_BYTES {
            return Err(SpiceError::Truncated {
                path: path.clone(),
                what: "the file record".into(),
                need: RECORD_BYTES,
                have: bytes.len(),
            });
        }
        match &bytes[88..96] {
            b"LTL-IEEE" => {}
            b"BIG-IEEE" => {
                return Err(bad(
                    "big-endian DAF (BIG-IEEE): this reader reads little-endian files only; convert it with NAIF's toxfr/tobin or bingo".into(),
                ))
            }
            f => {
                return Err(bad(format!(
                    "binary format word {:?} (expected 'LTL-IEEE')",
                    String::from_utf8_lossy(f)
                )))
            }
        }
        if &bytes[FTP_OFFSET..FTP_OFFSET + FTP_STRING.len()] != FTP_STRING {
            return Err(bad(
                "FTP validation string damaged: the file went through a text-mode transfer".into(),
            ));
        }
        let nd = u32_at(&bytes, 8) as usize;
        let ni = u32_at(&bytes, 12) as usize;
        let (want_nd, want_ni) = match kind {
            DafKind::Spk => (2, 6),
            DafKind::Pck => (2, 5),
        };
        if (nd, ni) != (want_nd, want_ni) {
            return Err(bad(format!(
                "ND = {nd}, NI = {ni}; a {} has ND = {want_nd}, NI = {want_ni}",
                kind.name()
            )));
        }
        let internal_name = text(&bytes[16..76]);
        let fward = u32_at(&bytes, 76) as usize;
        let n_records = bytes.len().div_ceil(RECORD_BYTES);
        // Summary size in doubles, and bytes of one name.
        let ss = nd + ni.div_ceil(2);
        let nc = 8 * ss;
        let per_record = (RECORD_BYTES / 8 - 3) / ss;
        let mut summaries = Vec::new();
        let mut rec = fward;
        let mut visited = 0;
        while rec != 0 {
            visited += 1;
            if visited > n_records {
                return Err(bad("the summary records form a loop".into()));
            }
            let off = (rec - 1) * RECORD_BYTES;
            // The summary record and the name record after it.
            if rec < 2 || off + 2 * RECORD_BYTES > bytes.len() {
                return Err(SpiceError::Truncated {
                    path: path.clone(),
                    what: format!("summary record {rec} and its name record"),
                    need: off + 2 * RECORD_BYTES,
                    have: bytes.len(),
                });
            }
            let next = f64_at(&bytes, off);
            let count = f64_at(&bytes, off + 16);
            if !(next >= 0.0 && next.fract() == 0.0 && count >= 0.0 && count.fract() == 0.0)
                || count as usize > per_record
            {
                return Err(bad(format!(
                    "summary record {rec}: control words (next {next}, count {count}) invalid"
                )));
            }
            for k in 0..count as usize {
                let s = off + 24 + k * ss * 8;
                let doubles = (0..nd).map(|j| f64_at(&bytes, s + 8 * j)).collect();
                let ints = (0..ni)
                    .map(|j| i32_at(&bytes, s + 8 * nd + 4 * j))
                    .collect();
                let n0 = off + RECORD_BYTES + k * nc;
                summaries.push(Summary {
                    doubles,
                    ints,
                    name: text(&bytes[n0..n0 + nc]),
                });
            }
            rec = next as usize;
        }
        if summaries.is_empty() {
            return Err(bad("no segments".into()));
        }
        Ok(Daf {
            path,
            kind,
            internal_name,
            summaries,
            bytes,
        })
    }

    /// The doubles at 1-based word addresses `first ..= last`.
    pub fn words(&self, first: i32, last: i32, what: &str) -> Result<Vec<f64>, SpiceError> {
        if first < 1 || last < first {
            return Err(SpiceError::BadFile {
                path: self.path.clone(),
                what: format!("{what}: word addresses {first} .. {last} invalid"),
            });
        }
        let (a, b) = ((first as usize - 1) * 8, last as usize * 8);
        if b > self.bytes.len() {
            return Err(SpiceError::Truncated {
                path: self.path.clone(),
                what: format!("{what} (words {first} .. {last})"),
                need: b,
                have: self.bytes.len(),
            });
        }
        Ok(self.bytes[a..b]
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect())
    }
}
