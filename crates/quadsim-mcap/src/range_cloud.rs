//! `/ranges/points`: the range finder's beams as a `foxglove.PointCloud` in `base_link` (one
//! point per beam, its direction times its reading: a beam that hits nothing reads the maximum
//! range), so that Foxglove's 3-D panel draws what the vehicle senses.
//!
//! Encoded by hand with prost's field encoders against Foxglove's own schema: the SDK's
//! `PointCloud` holds its points as `bytes::Bytes`, which would be a new allocation per message;
//! this keeps one buffer and rewrites it.

use foxglove::messages::packed_element_field::NumericType;
use foxglove::messages::{PackedElementField, Pose, Quaternion, Timestamp, Vector3};
use prost::encoding::{bytes as pb_bytes, fixed32, message, string};

use crate::channels::BODY_FRAME;

/// Bytes per point: x, y, z as `float32`.
const STRIDE: u32 = 12;

/// The range finder's cloud, kept and rewritten at every record.
#[derive(Debug, Clone)]
pub(crate) struct RangeCloud {
    directions_body: Vec<[f64; 3]>,
    timestamp: Timestamp,
    frame_id: String,
    pose: Pose,
    fields: Vec<PackedElementField>,
    data: Vec<u8>,
}

impl RangeCloud {
    /// The cloud of beams along `directions_body` (unit vectors, body frame).
    pub(crate) fn new(directions_body: &[[f64; 3]]) -> Self {
        let field = |name: &str, offset: u32| PackedElementField {
            name: name.into(),
            offset,
            r#type: NumericType::Float32 as i32,
        };
        Self {
            directions_body: directions_body.to_vec(),
            timestamp: Timestamp::new(0, 0),
            frame_id: BODY_FRAME.into(),
            pose: Pose {
                position: Some(Vector3::default()),
                orientation: Some(Quaternion {
                    w: 1.0,
                    ..Quaternion::default()
                }),
            },
            fields: vec![field("x", 0), field("y", 4), field("z", 8)],
            data: Vec::with_capacity(directions_body.len() * STRIDE as usize),
        }
    }

    /// The points of `ranges_m` (one per beam, m) at `timestamp`.
    pub(crate) fn set(&mut self, timestamp: Timestamp, ranges_m: &[f64]) {
        self.timestamp = timestamp;
        self.data.clear();
        for (d, r) in self.directions_body.iter().zip(ranges_m) {
            for c in d {
                self.data.extend_from_slice(&((c * r) as f32).to_le_bytes());
            }
        }
    }

    fn body_len(&self) -> usize {
        message::encoded_len(1, &self.timestamp)
            + string::encoded_len(2, &self.frame_id)
            + message::encoded_len(3, &self.pose)
            + fixed32::encoded_len(4, &STRIDE)
            + message::encoded_len_repeated(5, &self.fields)
            + pb_bytes::encoded_len(6, &self.data)
    }
}

impl foxglove::Encode for RangeCloud {
    type Error = foxglove::FoxgloveError;

    fn get_schema() -> Option<foxglove::Schema> {
        <foxglove::messages::PointCloud as foxglove::Encode>::get_schema()
    }

    fn get_message_encoding() -> String {
        "protobuf".to_string()
    }

    fn encode(&self, buf: &mut impl foxglove::bytes::BufMut) -> Result<(), Self::Error> {
        let required = self.body_len();
        if required > buf.remaining_mut() {
            return Err(foxglove::FoxgloveError::EncodeError(
                "insufficient buffer".to_string(),
            ));
        }
        message::encode(1, &self.timestamp, buf);
        string::encode(2, &self.frame_id, buf);
        message::encode(3, &self.pose, buf);
        fixed32::encode(4, &STRIDE, buf);
        message::encode_repeated(5, &self.fields, buf);
        pb_bytes::encode(6, &self.data, buf);
        Ok(())
    }

    fn encoded_len(&self) -> Option<usize> {
        Some(self.body_len())
    }
}

#[cfg(test)]
mod tests {
    use foxglove::Encode;
    use prost::Message;

    use super::*;

    #[test]
    fn the_cloud_decodes_as_foxgloves_point_cloud_with_one_point_per_beam() {
        let mut cloud = RangeCloud::new(&[[1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]);
        cloud.set(Timestamp::new(3, 500), &[2.5, 0.75]);
        let mut buf = Vec::new();
        cloud.encode(&mut buf).unwrap();
        assert_eq!(Some(buf.len()), cloud.encoded_len());
        let decoded = foxglove::messages::PointCloud::decode(&*buf).unwrap();
        assert_eq!(decoded.frame_id, "base_link");
        assert_eq!(decoded.point_stride, 12);
        assert_eq!(decoded.timestamp, Some(Timestamp::new(3, 500)));
        let point = |i: usize, k: usize| {
            let at = i * 12 + k * 4;
            f32::from_le_bytes(decoded.data[at..at + 4].try_into().unwrap())
        };
        assert_eq!(decoded.data.len(), 24);
        assert_eq!((point(0, 0), point(0, 1), point(0, 2)), (2.5, 0.0, 0.0));
        assert_eq!((point(1, 0), point(1, 1), point(1, 2)), (0.0, 0.0, -0.75));
        let names: Vec<&str> = decoded.fields.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["x", "y", "z"]);
    }
}
