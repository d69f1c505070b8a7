//! The envelope of a serialized FMU state (`fmi2SerializeFMUstate`): versioned, bound to the
//! FMU's GUID and checksummed, so a bit flip, a truncation, a state of another FMU or of an
//! older layout is refused by `fmi2DeSerializeFMUstate` before its payload is looked at.
//!
//! Layout (integers little-endian):
//!
//! | bytes | field |
//! |---|---|
//! | 8 | magic `b"FMI2STAT"` |
//! | 4 | payload format version (the model's own, [`seal`]'s `version`) |
//! | 4 | GUID length G |
//! | G | GUID (UTF-8) |
//! | 8 | payload length P |
//! | P | payload (the model's serialization) |
//! | 8 | FNV-1a 64 of everything before it |
//!
//! followed by nothing but padding (spaces or zeros: a master may hand a larger buffer). FNV-1a
//! detects every change confined to one byte (each step is a bijection of the running hash),
//! so every single bit flip; it is a corruption check, not an authentication: a crafted state
//! with a recomputed checksum passes it, which is why the models also check the payload's
//! internal consistency.

const MAGIC: &[u8; 8] = b"FMI2STAT";

/// FNV-1a 64-bit hash.
pub fn fnv1a64(data: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in data {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Wraps a payload for `guid` at format `version`.
pub fn seal(guid: &str, version: u32, payload: &[u8]) -> Vec<u8> {
    let mut b = Vec::with_capacity(payload.len() + guid.len() + 32);
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&version.to_le_bytes());
    b.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    b.extend_from_slice(guid.as_bytes());
    b.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    b.extend_from_slice(payload);
    let h = fnv1a64(&b);
    b.extend_from_slice(&h.to_le_bytes());
    b
}

/// The payload of a sealed state, if it is one of `guid` at format `version`, intact.
pub fn open<'a>(bytes: &'a [u8], guid: &str, version: u32) -> Result<&'a [u8], String> {
    let take = |at: usize, n: usize| -> Result<&'a [u8], String> {
        at.checked_add(n)
            .and_then(|end| bytes.get(at..end))
            .ok_or_else(|| format!("truncated: {} bytes", bytes.len()))
    };
    if take(0, 8)? != MAGIC {
        return Err("not a serialized FMU state of this export layer (bad magic)".into());
    }
    let u32_at = |at| take(at, 4).map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes")));
    let found_version = u32_at(8)?;
    let guid_len = u32_at(12)? as usize;
    let found_guid = take(16, guid_len)?;
    let at = 16 + guid_len;
    let payload_len = u64::from_le_bytes(take(at, 8)?.try_into().expect("8 bytes"));
    let payload_len = usize::try_from(payload_len).map_err(|_| "payload length overflows")?;
    let payload = take(at + 8, payload_len)?;
    let end = at + 8 + payload_len;
    let stored = u64::from_le_bytes(take(end, 8)?.try_into().expect("8 bytes"));
    let computed = fnv1a64(&bytes[..end]);
    if stored != computed {
        return Err(format!(
            "checksum mismatch (stored {stored:#018x}, computed {computed:#018x}): the state is corrupt"
        ));
    }
    if bytes[end + 8..].iter().any(|&c| c != b' ' && c != 0) {
        return Err("bytes after the end of the state".into());
    }
    if found_guid != guid.as_bytes() {
        return Err(format!(
            "the state was serialized by an FMU with GUID {}, this one is {guid}",
            String::from_utf8_lossy(found_guid)
        ));
    }
    if found_version != version {
        return Err(format!(
            "state format version {found_version}, this FMU reads version {version}"
        ));
    }
    Ok(payload)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_single_bit_flip_and_truncation_is_detected() {
        let sealed = seal("{guid}", 3, br#"{"x":1.5}"#);
        assert_eq!(open(&sealed, "{guid}", 3).unwrap(), br#"{"x":1.5}"#);
        let mut padded = sealed.clone();
        padded.extend_from_slice(b"    \0\0");
        assert!(open(&padded, "{guid}", 3).is_ok());
        for i in 0..sealed.len() * 8 {
            let mut b = sealed.clone();
            b[i / 8] ^= 1 << (i % 8);
            assert!(open(&b, "{guid}", 3).is_err(), "flip of bit {i} accepted");
        }
        for n in 0..sealed.len() {
            assert!(open(&sealed[..n], "{guid}", 3).is_err(), "cut at {n}");
        }
        assert!(open(&sealed, "{other}", 3).unwrap_err().contains("GUID"));
        assert!(open(&sealed, "{guid}", 4)
            .unwrap_err()
            .contains("version 3"));
    }
}
