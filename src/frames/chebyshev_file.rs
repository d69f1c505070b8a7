//! The project's compact Chebyshev record files: the container shared by the ephemeris
//! ("SXDEPH", read by `environment::ephemeris`) and the lunar libration angles ("SXLIBR", read
//! by [`crate::frames::moon_orientation`]). It lives here, in `frames`, because that is the
//! lower of the two readers' layers. Both files are written by `scripts/extract_ephemeris.py`,
//! whose docstring is the format's full description.
//!
//! # Format version 2 (issue 19)
//!
//! A 512-byte header (magic, version, header length, source name, provenance, window, record
//! length, record count and length, block descriptors, file-specific constants, padding) and
//! then the records, all little-endian. The u64 at offset 312 is the FNV-1a 64 hash of **every
//! byte of the file**, header and records, with the eight bytes of the hash itself taken as
//! zero. Version 1 hashed the records only, so an edited EMRAT, AU, window or descriptor was
//! read as if valid; this reader refuses version 1 and says to regenerate the file.
//!
//! Validation is structural (the header's numbers agree with each other and with the file's
//! length, record spans follow the window, every value is finite) and then the checksum: a
//! damaged file fails one of them, an edited one (re-sealed or not) cannot change the numbers
//! silently unless its editor recomputes the hash on purpose.

use crate::frames::time::{JD_J2000, SECONDS_PER_DAY};
use std::path::Path;

/// Header length in bytes: records start here.
pub const HEADER_LEN: usize = 512;
/// The version this reader reads.
pub const FORMAT_VERSION: u32 = 2;
/// Offset of the u64 checksum in the header.
pub const CHECKSUM_OFFSET: usize = 312;
/// Largest number of Chebyshev coefficients per component the readers accept.
pub const MAX_COEFFICIENTS: usize = 32;
/// The script that writes the files (named in the errors that ask for a regeneration).
pub const WRITER: &str = "scripts/extract_ephemeris.py";

/// FNV-1a 64-bit hash (the writer's `fnv1a64`).
pub fn fnv1a64(data: &[u8]) -> u64 {
    fnv1a64_continue(0xcbf2_9ce4_8422_2325, data)
}

fn fnv1a64_continue(mut h: u64, data: &[u8]) -> u64 {
    for &b in data {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The version-2 checksum of a whole file: FNV-1a 64 of all its bytes with the checksum field
/// (offsets 312..320) taken as zero. `bytes` must hold at least the header.
pub fn file_checksum(bytes: &[u8]) -> u64 {
    let h = fnv1a64_continue(0xcbf2_9ce4_8422_2325, &bytes[..CHECKSUM_OFFSET]);
    let h = fnv1a64_continue(h, &[0u8; 8]);
    fnv1a64_continue(h, &bytes[CHECKSUM_OFFSET + 8..])
}

/// Writes the version-2 checksum of `bytes` into its header (for tests and tools that build a
/// valid file from an edited one).
pub fn seal(bytes: &mut [u8]) {
    let h = file_checksum(bytes);
    bytes[CHECKSUM_OFFSET..CHECKSUM_OFFSET + 8].copy_from_slice(&h.to_le_bytes());
}

/// Little-endian readers of header fields (the caller has checked the header's length).
pub fn rd_u32(b: &[u8], off: usize) -> u32 {
    u32::from_le_bytes(b[off..off + 4].try_into().expect("4 bytes"))
}
pub fn rd_u64(b: &[u8], off: usize) -> u64 {
    u64::from_le_bytes(b[off..off + 8].try_into().expect("8 bytes"))
}
pub fn rd_f64(b: &[u8], off: usize) -> f64 {
    f64::from_le_bytes(b[off..off + 8].try_into().expect("8 bytes"))
}
/// A NUL-padded ASCII field.
pub fn rd_str(b: &[u8]) -> String {
    let end = b.iter().position(|&c| c == 0).unwrap_or(b.len());
    String::from_utf8_lossy(&b[..end]).into_owned()
}

/// Layout of one block (a body, or the three libration angles) within a record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BlockLayout {
    /// Chebyshev coefficients per component per subinterval.
    pub n_coef: usize,
    /// Subintervals per record.
    pub n_sub: usize,
    /// Index of the first coefficient within a record (f64 units).
    pub offset: usize,
}

/// Why a file was refused (the readers add the file's name and their own wording).
#[derive(Debug, Clone, PartialEq)]
pub enum ContainerError {
    BadMagic {
        found: Vec<u8>,
    },
    /// Version 1 (checksum over the records only) or another version.
    UnsupportedVersion {
        found: u32,
    },
    Truncated {
        what: &'static str,
        expected: usize,
        found: usize,
    },
    BadHeader(String),
    BadRecord {
        index: usize,
        what: String,
    },
    Checksum {
        expected: u64,
        found: u64,
    },
}

impl ContainerError {
    /// The reader's message for an unsupported version: version 1 is named as the old format
    /// with the way out.
    pub fn version_message(found: u32) -> String {
        if found == 1 {
            format!(
                "format version 1 is no longer read: its checksum does not cover the header \
                 (EMRAT, AU, window, layout); regenerate the file with `python3 {WRITER}` \
                 (this reader reads version {FORMAT_VERSION})"
            )
        } else {
            format!(
                "format version {found} not supported (this reader reads version \
                 {FORMAT_VERSION}; `python3 {WRITER}` writes it)"
            )
        }
    }
}

/// A validated file: the header's common fields ([`record_values`] reads its records).
#[derive(Debug, Clone)]
pub struct ChebyshevFile {
    pub source: String,
    pub provenance: String,
    pub start_jd: f64,
    pub end_jd: f64,
    /// Window start, TDB seconds since J2000 (an exact multiple of 43 200 s).
    pub start_s: f64,
    pub end_s: f64,
    pub record_s: f64,
    pub n_records: usize,
    pub record_len: usize,
    pub blocks: Vec<BlockLayout>,
}

/// The records of a file [`parse`] accepted, `n_records × record_len` values in file order.
/// The readers copy what they keep in the layout they evaluate (the ephemeris keeps only its
/// four-lane copy: a second decoded copy of its 2.9 MB was 716 page faults, ≈ 2 ms of every
/// Sun/Moon run's start).
pub fn record_values(bytes: &[u8]) -> impl Iterator<Item = f64> + '_ {
    f64s(&bytes[HEADER_LEN..])
}

/// The little-endian f64 values of `bytes` (a whole number of them; a remainder is ignored).
pub fn f64s(bytes: &[u8]) -> impl Iterator<Item = f64> + '_ {
    bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
}

/// Reads a file bounded (regular files only, at most [`crate::limits::MAX_DATA_FILE_BYTES`]):
/// `/dev/zero` or a FIFO named in a scenario or an FMU state must neither read forever nor
/// block.
pub fn read(path: &Path) -> Result<Vec<u8>, std::io::Error> {
    crate::limits::read_regular_file(path, crate::limits::MAX_DATA_FILE_BYTES).map_err(
        |e| match e {
            crate::limits::ReadError::Io(io) => io,
            other => std::io::Error::other(other.to_string()),
        },
    )
}

/// Parses and validates `bytes` as a file with `magic` and one block per name of `blocks`
/// (descriptors at offset 224, 12 bytes each, contiguous from record offset 2). The caller
/// reads and checks its own constants (offsets 264..312) from `bytes` afterwards: the checksum
/// has covered them.
pub fn parse(
    bytes: &[u8],
    magic: &[u8; 8],
    blocks: &[&str],
) -> Result<ChebyshevFile, ContainerError> {
    let bad = ContainerError::BadHeader;
    if bytes.len() < 8 || bytes[..8] != magic[..] {
        return Err(ContainerError::BadMagic {
            found: bytes[..bytes.len().min(8)].to_vec(),
        });
    }
    if bytes.len() < HEADER_LEN {
        return Err(ContainerError::Truncated {
            what: "header",
            expected: HEADER_LEN,
            found: bytes.len(),
        });
    }
    let version = rd_u32(bytes, 8);
    if version != FORMAT_VERSION {
        return Err(ContainerError::UnsupportedVersion { found: version });
    }
    let header_len = rd_u32(bytes, 12) as usize;
    if header_len != HEADER_LEN {
        return Err(bad(format!(
            "header length {header_len}, expected {HEADER_LEN}"
        )));
    }
    let start_jd = rd_f64(bytes, 192);
    let end_jd = rd_f64(bytes, 200);
    let record_days = rd_f64(bytes, 208);
    let n_records = rd_u32(bytes, 216) as usize;
    let record_len = rd_u32(bytes, 220) as usize;
    assert!(
        224 + 12 * blocks.len() <= 264,
        "descriptors overlap the constants"
    );
    let layouts: Vec<BlockLayout> = (0..blocks.len())
        .map(|i| {
            let o = 224 + 12 * i;
            BlockLayout {
                n_coef: rd_u32(bytes, o) as usize,
                n_sub: rd_u32(bytes, o + 4) as usize,
                offset: rd_u32(bytes, o + 8) as usize,
            }
        })
        .collect();

    // Header consistency.
    if !(record_days > 0.0 && record_days.is_finite()) {
        return Err(bad(format!("record length {record_days} days")));
    }
    if n_records == 0 {
        return Err(bad("no records".into()));
    }
    if !(start_jd.is_finite() && (end_jd - start_jd - n_records as f64 * record_days).abs() < 1e-9)
    {
        return Err(bad(format!(
            "window JD {start_jd} .. {end_jd} does not hold {n_records} records of {record_days} days"
        )));
    }
    // Record boundaries must fall on half days so that offsets in seconds are exact.
    let start_s = (start_jd - JD_J2000) * SECONDS_PER_DAY;
    let record_s = record_days * SECONDS_PER_DAY;
    if (start_s / 43_200.0).fract() != 0.0 || (record_s / 43_200.0).fract() != 0.0 {
        return Err(bad(format!(
            "window start JD {start_jd} or record length {record_days} d not on a half day"
        )));
    }
    let mut expected_off = 2;
    for (b, label) in layouts.iter().zip(blocks) {
        if b.n_coef < 2 || b.n_coef > MAX_COEFFICIENTS || b.n_sub == 0 || b.offset != expected_off {
            return Err(bad(format!(
                "{label} descriptor (n_coef {}, n_sub {}, offset {}) invalid (need 2 ≤ n_coef ≤ {MAX_COEFFICIENTS}, n_sub ≥ 1, offset {expected_off})",
                b.n_coef, b.n_sub, b.offset
            )));
        }
        if (record_s / b.n_sub as f64 / 43_200.0).fract() != 0.0 {
            return Err(bad(format!(
                "{label} subinterval of {record_days}/{} days not on a half day",
                b.n_sub
            )));
        }
        // Checked: a corrupt descriptor must be an error, not an overflow.
        expected_off = 3usize
            .checked_mul(b.n_coef)
            .and_then(|x| x.checked_mul(b.n_sub))
            .and_then(|x| x.checked_add(expected_off))
            .filter(|x| *x <= u32::MAX as usize)
            .ok_or_else(|| bad(format!("{label} descriptor n_sub {} too large", b.n_sub)))?;
    }
    if record_len != expected_off {
        return Err(bad(format!(
            "record length {record_len} f64, descriptors imply {expected_off}"
        )));
    }
    let expected_len = n_records
        .checked_mul(record_len)
        .and_then(|x| x.checked_mul(8))
        .and_then(|x| x.checked_add(HEADER_LEN))
        .unwrap_or(usize::MAX);
    if bytes.len() < expected_len {
        return Err(ContainerError::Truncated {
            what: "records",
            expected: expected_len,
            found: bytes.len(),
        });
    }
    if bytes.len() > expected_len {
        return Err(bad(format!(
            "{} trailing bytes after the last record",
            bytes.len() - expected_len
        )));
    }
    let expected = rd_u64(bytes, CHECKSUM_OFFSET);
    let found = file_checksum(bytes);
    if found != expected {
        return Err(ContainerError::Checksum { expected, found });
    }

    for (i, rec) in bytes[HEADER_LEN..].chunks_exact(8 * record_len).enumerate() {
        let value = |k: usize| rd_f64(rec, 8 * k);
        let s = start_jd + i as f64 * record_days;
        if value(0) != s || value(1) != s + record_days {
            return Err(ContainerError::BadRecord {
                index: i,
                what: format!(
                    "spans JD {} .. {}, expected {} .. {}",
                    value(0),
                    value(1),
                    s,
                    s + record_days
                ),
            });
        }
        // Checked whole first (no early exit, so it vectorises), the position only on failure.
        if !f64s(rec).fold(true, |ok, v| ok & v.is_finite()) {
            let k = f64s(rec).position(|v| !v.is_finite()).unwrap_or(0);
            return Err(ContainerError::BadRecord {
                index: i,
                what: format!("non-finite value at position {k}"),
            });
        }
    }
    Ok(ChebyshevFile {
        source: rd_str(&bytes[16..32]),
        provenance: rd_str(&bytes[32..192]),
        start_jd,
        end_jd,
        start_s,
        end_s: start_s + n_records as f64 * record_s,
        record_s,
        n_records,
        record_len,
        blocks: layouts,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_matches_the_published_test_vectors() {
        // FNV-1a 64 test vectors (Fowler, Noll, Vo; the reference implementation's test suite).
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn file_checksum_is_the_hash_with_the_field_zeroed() {
        let mut b: Vec<u8> = (0..600u32).map(|i| (i * 7 + 3) as u8).collect();
        let mut zeroed = b.clone();
        zeroed[CHECKSUM_OFFSET..CHECKSUM_OFFSET + 8].fill(0);
        assert_eq!(file_checksum(&b), fnv1a64(&zeroed));
        seal(&mut b);
        assert_eq!(rd_u64(&b, CHECKSUM_OFFSET), fnv1a64(&zeroed));
        // The field's own bytes do not enter: sealing twice gives the same hash.
        let h = rd_u64(&b, CHECKSUM_OFFSET);
        seal(&mut b);
        assert_eq!(rd_u64(&b, CHECKSUM_OFFSET), h);
    }
}
