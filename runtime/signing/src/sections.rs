//! The top level of a WebAssembly binary: an 8-byte header, then
//! sections, each an id byte, a LEB128 `u32` size and that many bytes.
//! Custom sections (id 0) start with a LEB128-prefixed name. Only this
//! outer layer is read, with every length checked against what is left,
//! so a truncated or hostile file is an error, never a panic; what is
//! inside the other sections is the validator's business.

use std::ops::Range;

use crate::SignatureError;

/// One top-level section.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Section {
    pub id: u8,
    /// From the id byte to the end of the payload: what to cut to remove it.
    pub whole: Range<usize>,
    /// The payload alone.
    pub payload: Range<usize>,
}

pub(crate) const HEADER_LEN: usize = 8;
const CUSTOM: u8 = 0;

/// Whether the header says component (layer 1) rather than core module.
pub(crate) fn is_component(bytes: &[u8]) -> bool {
    bytes.len() >= HEADER_LEN && &bytes[0..4] == b"\0asm" && bytes[6..8] == [1, 0]
}

/// Every top-level section, in file order.
pub(crate) fn sections(bytes: &[u8]) -> Result<Vec<Section>, SignatureError> {
    if bytes.len() < HEADER_LEN || &bytes[0..4] != b"\0asm" {
        return Err(SignatureError::NotWasm);
    }
    let mut out = Vec::new();
    let mut at = HEADER_LEN;
    while at < bytes.len() {
        let start = at;
        let id = bytes[at];
        at += 1;
        let size = read_u32(bytes, &mut at).map_err(|why| malformed(start, format!("its size {why}")))? as usize;
        let end = at.checked_add(size).filter(|&e| e <= bytes.len()).ok_or_else(|| malformed(start, format!("its size {size} runs past the end of the file ({} bytes)", bytes.len())))?;
        out.push(Section { id, whole: start..end, payload: at..end });
        at = end;
    }
    Ok(out)
}

/// A custom section's name and data, borrowed from the file.
pub(crate) type Custom<'a> = (&'a [u8], &'a [u8]);

/// The name and the data of a custom section; `None` for any other id.
pub(crate) fn custom<'a>(bytes: &'a [u8], s: &Section) -> Result<Option<Custom<'a>>, SignatureError> {
    if s.id != CUSTOM {
        return Ok(None);
    }
    let payload = &bytes[s.payload.clone()];
    let mut at = 0;
    let len = read_u32(payload, &mut at).map_err(|why| malformed(s.whole.start, format!("the length of its custom-section name {why}")))? as usize;
    let end = at.checked_add(len).filter(|&e| e <= payload.len()).ok_or_else(|| malformed(s.whole.start, "its custom-section name runs past the section".into()))?;
    Ok(Some((&payload[at..end], &payload[end..])))
}

/// A custom section holding `data` under `name`, ready to append.
pub(crate) fn encode_custom(name: &str, data: &[u8]) -> Vec<u8> {
    let mut payload = Vec::with_capacity(name.len() + data.len() + 5);
    write_u32(&mut payload, name.len() as u32);
    payload.extend_from_slice(name.as_bytes());
    payload.extend_from_slice(data);
    let mut out = vec![CUSTOM];
    write_u32(&mut out, payload.len() as u32);
    out.extend_from_slice(&payload);
    out
}

/// An unsigned LEB128 of at most 5 bytes that fits 32 bits.
fn read_u32(bytes: &[u8], at: &mut usize) -> Result<u32, String> {
    let mut value: u32 = 0;
    for i in 0..5 {
        let Some(&b) = bytes.get(*at) else {
            return Err("is cut off by the end of the data".into());
        };
        *at += 1;
        if i == 4 && b > 0x0f {
            return Err("does not fit 32 bits".into());
        }
        value |= u32::from(b & 0x7f) << (7 * i);
        if b & 0x80 == 0 {
            return Ok(value);
        }
    }
    Err("does not fit 32 bits".into())
}

fn write_u32(out: &mut Vec<u8>, mut v: u32) {
    loop {
        let b = (v & 0x7f) as u8;
        v >>= 7;
        if v == 0 {
            out.push(b);
            return;
        }
        out.push(b | 0x80);
    }
}

fn malformed(offset: usize, why: String) -> SignatureError {
    SignatureError::Malformed(format!("the section at byte {offset}: {why}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: [u8; 8] = [0, b'a', b's', b'm', 0x0d, 0, 1, 0];

    fn file(rest: &[u8]) -> Vec<u8> {
        [&HEADER[..], rest].concat()
    }

    #[test]
    fn walks_sections_and_reads_custom_names() {
        let section = encode_custom("name", b"xy");
        let bytes = file(&[&[1, 2, 0xaa, 0xbb][..], &section].concat());
        let s = sections(&bytes).unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!((s[0].id, s[0].whole.clone(), s[0].payload.clone()), (1, 8..12, 10..12));
        assert_eq!(custom(&bytes, &s[0]).unwrap(), None);
        assert_eq!(custom(&bytes, &s[1]).unwrap(), Some((&b"name"[..], &b"xy"[..])));
        assert!(is_component(&bytes));
    }

    #[test]
    fn leb128_round_trips_at_the_edges() {
        for v in [0, 1, 127, 128, 16_383, 16_384, u32::MAX] {
            let mut out = Vec::new();
            write_u32(&mut out, v);
            let mut at = 0;
            assert_eq!(read_u32(&out, &mut at), Ok(v));
            assert_eq!(at, out.len());
        }
    }

    #[test]
    fn malformed_layouts_are_errors() {
        // Truncated LEB128 size, a size past the end, a size over 32 bits,
        // a custom name longer than its section, a missing header.
        for (bytes, says) in
            [(file(&[1, 0x80]), "cut off"), (file(&[1, 5, 0]), "runs past the end"), (file(&[1, 0xff, 0xff, 0xff, 0xff, 0x7f]), "32 bits"), (file(&[1, 0x80, 0x80, 0x80, 0x80, 0x80, 0]), "32 bits")]
        {
            let e = sections(&bytes).unwrap_err().to_string();
            assert!(e.contains(says), "{e}");
        }
        let bytes = file(&[0, 2, 9, b'a']);
        let s = sections(&bytes).unwrap();
        assert!(custom(&bytes, &s[0]).unwrap_err().to_string().contains("name runs past"));
        assert_eq!(sections(b"\0as"), Err(SignatureError::NotWasm));
        assert_eq!(sections(&HEADER).unwrap(), vec![]);
    }
}
