//! The rosbridge v2 wire format as SPAT speaks it: incoming operations, outgoing frames
//! with the per-subscription encodings (`none`, `png`, `cbor`) and fragmentation.
//!
//! The protocol (rosbridge v2.0, the transport the thesis builds on in Ch. 3) carries JSON
//! objects with an `op` field. A message the server sends may be split into `fragment`
//! operations (`id`, `data` = a slice of the JSON text, `num`, `total`), packed into a PNG
//! image (`png` op: the JSON text as the RGB bytes of an image, base64) or sent as one
//! CBOR-encoded binary frame.

use base64::Engine;
use serde_json::{Value, json};

/// One outgoing WebSocket frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Frame {
    Text(String),
    Binary(Vec<u8>),
}

/// How a subscriber wants its messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Compression {
    #[default]
    None,
    Png,
    Cbor,
}

impl Compression {
    /// The `compression` field of a `subscribe` or `call_service` (absent = `none`).
    pub fn parse(v: Option<&Value>) -> Result<Compression, String> {
        match v {
            None | Some(Value::Null) => Ok(Compression::None),
            Some(Value::String(s)) => match s.as_str() {
                "none" | "" => Ok(Compression::None),
                "png" => Ok(Compression::Png),
                "cbor" => Ok(Compression::Cbor),
                other => Err(format!(
                    "compression {other:?} is not supported: use none, png or cbor"
                )),
            },
            Some(_) => Err("compression must be a string".into()),
        }
    }
}

/// Encodes a whole message as the frames that carry it.
///
/// `fragment_size` (characters of JSON text, or of the base64 PNG data) splits a large
/// message into numbered parts that share `id`; CBOR frames are never fragmented (the
/// protocol fragments text only).
pub fn encode(msg: &Value, compression: Compression, fragment_size: Option<usize>) -> Vec<Frame> {
    match compression {
        Compression::Cbor => {
            let mut out = Vec::new();
            match ciborium::into_writer(msg, &mut out) {
                Ok(()) => vec![Frame::Binary(out)],
                // A serde_json value always encodes; keep the message rather than lose it.
                Err(_) => vec![Frame::Text(msg.to_string())],
            }
        }
        Compression::None => {
            let text = msg.to_string();
            match fragment_size {
                Some(n) if n > 0 && text.len() > n => fragments(&text, n, msg),
                _ => vec![Frame::Text(text)],
            }
        }
        Compression::Png => {
            let data = png_pack(msg.to_string().as_bytes());
            match fragment_size {
                Some(n) if n > 0 && data.len() > n => {
                    let id = msg_id(msg);
                    let parts: Vec<&str> = split_chars(&data, n);
                    let total = parts.len();
                    parts
                        .into_iter()
                        .enumerate()
                        .map(|(num, d)| {
                            Frame::Text(
                                json!({"op": "png", "id": id, "data": d, "num": num, "total": total})
                                    .to_string(),
                            )
                        })
                        .collect()
                }
                _ => vec![Frame::Text(json!({"op": "png", "data": data}).to_string())],
            }
        }
    }
}

fn msg_id(msg: &Value) -> String {
    msg.get("id")
        .and_then(Value::as_str)
        .map(str::to_string)
        .unwrap_or_else(|| format!("fragment:{:016x}", rand::random::<u64>()))
}

/// Splits `s` into pieces of at most `n` bytes on character boundaries.
fn split_chars(s: &str, n: usize) -> Vec<&str> {
    let mut parts = Vec::new();
    let mut rest = s;
    while !rest.is_empty() {
        let mut cut = n.min(rest.len());
        while !rest.is_char_boundary(cut) {
            cut -= 1;
        }
        if cut == 0 {
            // `n` is smaller than one character: take the whole character.
            cut = rest.chars().next().map_or(rest.len(), char::len_utf8);
        }
        let (a, b) = rest.split_at(cut);
        parts.push(a);
        rest = b;
    }
    parts
}

fn fragments(text: &str, n: usize, msg: &Value) -> Vec<Frame> {
    let id = msg_id(msg);
    let parts = split_chars(text, n);
    let total = parts.len();
    parts
        .into_iter()
        .enumerate()
        .map(|(num, d)| {
            Frame::Text(
                json!({"op": "fragment", "id": id, "data": d, "num": num, "total": total})
                    .to_string(),
            )
        })
        .collect()
}

/// The rosbridge PNG packing: the bytes of the JSON text are the RGB samples of an
/// 8-bit image about as wide as it is tall, padded with spaces (JSON whitespace) to fill
/// the last row; the PNG file is returned base64-encoded.
pub fn png_pack(bytes: &[u8]) -> String {
    let len = bytes.len().max(1);
    let pixels = len.div_ceil(3);
    let width = ((pixels as f64).sqrt().floor() as usize).max(1);
    let height = pixels.div_ceil(width);
    let mut raw = bytes.to_vec();
    raw.resize(width * height * 3, b' ');
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, width as u32, height as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::High);
        let written = enc
            .write_header()
            .and_then(|mut w| w.write_image_data(&raw));
        if written.is_err() {
            return String::new();
        }
    }
    base64::engine::general_purpose::STANDARD.encode(out)
}

/// The inverse of [`png_pack`]: the JSON text with its padding (for tests and benches).
pub fn png_unpack(data: &str) -> Result<String, String> {
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(data)
        .map_err(|e| e.to_string())?;
    let dec = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = dec.read_info().map_err(|e| e.to_string())?;
    let mut buf = vec![0; reader.output_buffer_size().unwrap_or(0)];
    let info = reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
    buf.truncate(info.buffer_size());
    String::from_utf8(buf).map_err(|e| e.to_string())
}

/// A `status` message (rosbridge's error report). `problem` carries the same problem
/// document REST answers with (type, title, status, detail, field).
pub fn status(level: &str, id: Option<&str>, msg: &str, problem: Option<Value>) -> Value {
    let mut v = json!({"op": "status", "level": level, "msg": msg});
    if let Some(id) = id {
        v["id"] = json!(id);
    }
    if let Some(p) = problem {
        v["problem"] = p;
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trips_the_json_text() {
        let msg = json!({"op": "publish", "topic": "/t", "msg": {"a": "é", "b": [1, 2, 3]}});
        let Frame::Text(t) = &encode(&msg, Compression::Png, None)[0] else {
            panic!("text expected")
        };
        let v: Value = serde_json::from_str(t).unwrap();
        assert_eq!(v["op"], "png");
        let text = png_unpack(v["data"].as_str().unwrap()).unwrap();
        let back: Value = serde_json::from_str(text.trim_end()).unwrap();
        assert_eq!(back, msg);
    }

    #[test]
    fn fragments_reassemble() {
        let msg = json!({"op": "service_response", "id": "x", "values": {"s": "ü".repeat(100)}});
        let frames = encode(&msg, Compression::None, Some(17));
        assert!(frames.len() > 5);
        let mut text = String::new();
        for (i, f) in frames.iter().enumerate() {
            let Frame::Text(t) = f else { panic!() };
            let v: Value = serde_json::from_str(t).unwrap();
            assert_eq!(v["op"], "fragment");
            assert_eq!(v["num"], i);
            assert_eq!(v["total"], frames.len());
            text.push_str(v["data"].as_str().unwrap());
        }
        assert_eq!(serde_json::from_str::<Value>(&text).unwrap(), msg);
    }

    #[test]
    fn cbor_is_one_binary_frame() {
        let msg = json!({"op": "publish", "topic": "/t", "msg": {"p": 0.5}});
        let [Frame::Binary(b)] = &encode(&msg, Compression::Cbor, Some(3))[..] else {
            panic!("one binary frame expected")
        };
        let back: Value = ciborium::from_reader(&b[..]).unwrap();
        assert_eq!(back, msg);
    }

    #[test]
    fn unknown_compression_is_refused() {
        assert!(Compression::parse(Some(&json!("bson"))).is_err());
        assert_eq!(Compression::parse(None), Ok(Compression::None));
    }
}
