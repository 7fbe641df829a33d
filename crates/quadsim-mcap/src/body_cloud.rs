//! A `foxglove.PointCloud` in `base_link` (x, y, z as `float32`): the range finder's beams
//! (`/ranges/points`) and a lidar's returns (`/lidar/<name>`).
//!
//! Encoded by hand with prost's field encoders against Foxglove's own schema: the SDK's
//! `PointCloud` holds its points as `bytes::Bytes`, which would be a new allocation per message;
//! this keeps one buffer and rewrites it.

use foxglove::messages::packed_element_field::NumericType;
use foxglove::messages::{PackedElementField, Pose, Quaternion, Timestamp, Vector3};
use prost::encoding::{bytes as pb_bytes, fixed32, message, string};

/// Bytes per point: x, y, z as `float32`.
const STRIDE: u32 = 12;

/// A `foxglove.PointCloud` of points in `base_link`, kept and rewritten.
#[derive(Debug, Clone)]
pub(crate) struct BodyCloud {
    timestamp: Timestamp,
    frame_id: String,
    pose: Pose,
    fields: Vec<PackedElementField>,
    data: Vec<u8>,
}

impl BodyCloud {
    /// A cloud in `frame_id` (the vehicle's `base_link`) of up to `points` points before its
    /// buffer grows.
    pub(crate) fn new(frame_id: String, points: usize) -> Self {
        let field = |name: &str, offset: u32| PackedElementField {
            name: name.into(),
            offset,
            r#type: NumericType::Float32 as i32,
        };
        Self {
            timestamp: Timestamp::new(0, 0),
            frame_id,
            pose: Pose {
                position: Some(Vector3::default()),
                orientation: Some(Quaternion {
                    w: 1.0,
                    ..Quaternion::default()
                }),
            },
            fields: vec![field("x", 0), field("y", 4), field("z", 8)],
            data: Vec::with_capacity(points * STRIDE as usize),
        }
    }

    /// The cloud of `points` (body frame, m) at `timestamp`.
    pub(crate) fn set(&mut self, timestamp: Timestamp, points: impl Iterator<Item = [f32; 3]>) {
        self.timestamp = timestamp;
        self.data.clear();
        for p in points {
            for c in p {
                self.data.extend_from_slice(&c.to_le_bytes());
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

    fn encode_fields(&self, buf: &mut impl foxglove::bytes::BufMut) {
        message::encode(1, &self.timestamp, buf);
        string::encode(2, &self.frame_id, buf);
        message::encode(3, &self.pose, buf);
        fixed32::encode(4, &STRIDE, buf);
        message::encode_repeated(5, &self.fields, buf);
        pb_bytes::encode(6, &self.data, buf);
    }
}

crate::hand_encoded::hand_encoded!(BodyCloud, foxglove::messages::PointCloud);

#[cfg(test)]
mod tests {
    use foxglove::Encode;
    use prost::Message;

    use super::*;

    #[test]
    fn the_cloud_decodes_with_its_points_in_base_link() {
        let mut msg = BodyCloud::new(crate::channels::BODY_FRAME.into(), 4);
        let points = [[1.0f32, 2.0, 3.0], [-4.0, 0.5, 0.0]];
        msg.set(Timestamp::new(1, 0), points.iter().copied());
        let mut buf = Vec::new();
        msg.encode(&mut buf).unwrap();
        let decoded = foxglove::messages::PointCloud::decode(&*buf).unwrap();
        assert_eq!(decoded.frame_id, "base_link");
        assert_eq!(decoded.data.len(), 24);
        let y1 = f32::from_le_bytes(decoded.data[16..20].try_into().unwrap());
        assert_eq!(y1, 0.5);
    }
}
