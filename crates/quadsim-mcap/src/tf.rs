//! [`TfMsg`]: `/tf`'s `foxglove.FrameTransforms`, written by hand into the very bytes the SDK's
//! prost encoding gives (proto3: a scalar at its default, 0 or the empty string, is left out; a
//! present sub-message is written even when empty), without prost's call per key and field.

use foxglove::bytes::BufMut;
use foxglove::messages::{FrameTransform, FrameTransforms, Quaternion, Timestamp, Vector3};
use foxglove::protobuf::{encode_varint as put_varint, encoded_len_varint as varint_len};

use crate::hand_encoded::hand_encoded;

/// `/tf`: Foxglove's `FrameTransforms` (the sink keeps one and rewrites it in place), encoded
/// under the SDK's schema into the bytes the SDK would write.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TfMsg(pub FrameTransforms);

/// Bytes of a length-delimited field (key under 16) whose body is `body` bytes.
fn delimited_len(body: usize) -> usize {
    1 + varint_len(body as u64) + body
}

fn timestamp_len(t: &Timestamp) -> usize {
    let field = |v: u32| {
        if v == 0 {
            0
        } else {
            1 + varint_len(u64::from(v))
        }
    };
    field(t.sec()) + field(t.nsec())
}

/// Bytes of the doubles of a sub-message (9 per field not at 0).
fn doubles_len(values: &[f64]) -> usize {
    9 * values.iter().filter(|&&v| v != 0.0).count()
}

fn vector_values(v: &Vector3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn quaternion_values(q: &Quaternion) -> [f64; 4] {
    [q.x, q.y, q.z, q.w]
}

fn string_len(s: &str) -> usize {
    if s.is_empty() {
        0
    } else {
        delimited_len(s.len())
    }
}

fn transform_len(t: &FrameTransform) -> usize {
    t.timestamp
        .as_ref()
        .map_or(0, |s| delimited_len(timestamp_len(s)))
        + string_len(&t.parent_frame_id)
        + string_len(&t.child_frame_id)
        + t.translation
            .as_ref()
            .map_or(0, |v| delimited_len(doubles_len(&vector_values(v))))
        + t.rotation
            .as_ref()
            .map_or(0, |q| delimited_len(doubles_len(&quaternion_values(q))))
}

fn put_doubles(field: u8, values: &[f64], out: &mut impl BufMut) {
    out.put_u8((field << 3) | 2);
    put_varint(doubles_len(values) as u64, out);
    for (i, &v) in values.iter().enumerate() {
        if v != 0.0 {
            out.put_u8((((i + 1) as u8) << 3) | 1);
            out.put_f64_le(v);
        }
    }
}

fn put_string(field: u8, s: &str, out: &mut impl BufMut) {
    if !s.is_empty() {
        out.put_u8((field << 3) | 2);
        put_varint(s.len() as u64, out);
        out.put_slice(s.as_bytes());
    }
}

fn put_transform(t: &FrameTransform, out: &mut impl BufMut) {
    if let Some(stamp) = &t.timestamp {
        out.put_u8((1 << 3) | 2);
        put_varint(timestamp_len(stamp) as u64, out);
        for (field, v) in [(1u8, stamp.sec()), (2, stamp.nsec())] {
            if v != 0 {
                out.put_u8(field << 3);
                put_varint(u64::from(v), out);
            }
        }
    }
    put_string(2, &t.parent_frame_id, out);
    put_string(3, &t.child_frame_id, out);
    if let Some(v) = &t.translation {
        put_doubles(4, &vector_values(v), out);
    }
    if let Some(q) = &t.rotation {
        put_doubles(5, &quaternion_values(q), out);
    }
}

impl TfMsg {
    fn body_len(&self) -> usize {
        self.0
            .transforms
            .iter()
            .map(|t| delimited_len(transform_len(t)))
            .sum()
    }

    fn encode_fields(&self, out: &mut impl BufMut) {
        for t in &self.0.transforms {
            out.put_u8((1 << 3) | 2);
            put_varint(transform_len(t) as u64, out);
            put_transform(t, out);
        }
    }
}

hand_encoded!(TfMsg, FrameTransforms);

#[cfg(test)]
mod tests {
    use foxglove::Encode;

    use super::*;

    fn transform(
        stamp: Option<(u32, u32)>,
        parent: &str,
        child: &str,
        v: [f64; 7],
    ) -> FrameTransform {
        FrameTransform {
            timestamp: stamp.map(|(s, n)| Timestamp::new(s, n)),
            parent_frame_id: parent.into(),
            child_frame_id: child.into(),
            translation: Some(Vector3 {
                x: v[0],
                y: v[1],
                z: v[2],
            }),
            rotation: Some(Quaternion {
                x: v[3],
                y: v[4],
                z: v[5],
                w: v[6],
            }),
        }
    }

    /// The SDK's (prost's) bytes for the same message, over zeros, −0, NaN, infinities, long
    /// strings, empty and absent fields, timestamps at 0 and large, several transforms.
    #[test]
    fn the_bytes_are_the_sdks() {
        let values = [
            0.0,
            -0.0,
            1.5,
            -2.25e-300,
            f64::NAN,
            f64::INFINITY,
            1e300,
            0.1,
        ];
        let long = "r".repeat(200);
        let stamps = [
            None,
            Some((0, 0)),
            Some((0, 5)),
            Some((7, 0)),
            Some((u32::MAX, 999_999_999)),
        ];
        let mut cases = 0;
        for (k, stamp) in stamps.iter().enumerate() {
            for shift in 0..values.len() {
                let v: [f64; 7] =
                    std::array::from_fn(|i| values[(i * 3 + shift + k) % values.len()]);
                let mut tf = FrameTransforms {
                    transforms: vec![transform(*stamp, "world", "base_link", v)],
                };
                for i in 0..k {
                    let mut t = transform(*stamp, ["", "base_link"][i % 2], &long[..i * 60], v);
                    if i == 1 {
                        t.translation = None;
                        t.rotation = Some(Quaternion::default());
                    }
                    tf.transforms.push(t);
                }
                let mut sdk = Vec::new();
                tf.encode(&mut sdk).unwrap();
                let mut ours = Vec::new();
                let msg = TfMsg(tf);
                msg.encode(&mut ours).unwrap();
                assert_eq!(ours, sdk, "stamp {stamp:?}, values {v:?}");
                assert_eq!(msg.encoded_len(), Some(sdk.len()));
                cases += 1;
            }
        }
        assert_eq!(cases, 40);
    }
}
