//! The ray-cast sensors' messages, kept and rewritten at every frame: a depth image as
//! `foxglove.RawImage` (`32FC1`, metres along the optical axis) with its
//! `foxglove.CameraCalibration`, a lidar scan as `foxglove.PointCloud` in `base_link`.
//!
//! The image and the cloud are encoded by hand with prost's field encoders against Foxglove's own
//! schemas (as `/ranges/points` is): the SDK's messages hold their data as `bytes::Bytes`, a new
//! allocation per message; these keep one buffer each and rewrite it.

use foxglove::messages::packed_element_field::NumericType;
use foxglove::messages::{
    CameraCalibration, PackedElementField, Pose, Quaternion, Timestamp, Vector3,
};
use prost::encoding::{bytes as pb_bytes, fixed32, message, string};
use quadsim_core::{DepthImageFrame, PinholeIntrinsics, PointCloudFrame};

use crate::channels::BODY_FRAME;

/// The optical frame of camera `name` (REP 103's `_optical`: z forward, x right, y down), a
/// child of its link frame `name`, itself a child of `base_link`.
pub fn optical_frame(name: &str) -> String {
    format!("{name}_optical")
}

/// `foxglove.RawImage` of one depth camera, `32FC1`, little-endian.
#[derive(Debug, Clone)]
pub(crate) struct DepthImageMsg {
    timestamp: Timestamp,
    frame_id: String,
    width: u32,
    height: u32,
    encoding: String,
    step: u32,
    data: Vec<u8>,
}

impl DepthImageMsg {
    pub(crate) fn new(name: &str, k: &PinholeIntrinsics) -> Self {
        Self {
            timestamp: Timestamp::new(0, 0),
            frame_id: optical_frame(name),
            width: k.width,
            height: k.height,
            encoding: "32FC1".into(),
            step: 4 * k.width,
            data: Vec::with_capacity(4 * k.pixels()),
        }
    }

    pub(crate) fn set(&mut self, timestamp: Timestamp, image: &DepthImageFrame<'_>) {
        self.timestamp = timestamp;
        self.data.clear();
        for d in image.depth_m {
            self.data.extend_from_slice(&d.to_le_bytes());
        }
    }

    fn body_len(&self) -> usize {
        message::encoded_len(1, &self.timestamp)
            + string::encoded_len(7, &self.frame_id)
            + fixed32::encoded_len(2, &self.width)
            + fixed32::encoded_len(3, &self.height)
            + string::encoded_len(4, &self.encoding)
            + fixed32::encoded_len(5, &self.step)
            + pb_bytes::encoded_len(6, &self.data)
    }
}

impl foxglove::Encode for DepthImageMsg {
    type Error = foxglove::FoxgloveError;

    fn get_schema() -> Option<foxglove::Schema> {
        <foxglove::messages::RawImage as foxglove::Encode>::get_schema()
    }

    fn get_message_encoding() -> String {
        "protobuf".to_string()
    }

    fn encode(&self, buf: &mut impl foxglove::bytes::BufMut) -> Result<(), Self::Error> {
        if self.body_len() > buf.remaining_mut() {
            return Err(foxglove::FoxgloveError::EncodeError(
                "insufficient buffer".to_string(),
            ));
        }
        message::encode(1, &self.timestamp, buf);
        fixed32::encode(2, &self.width, buf);
        fixed32::encode(3, &self.height, buf);
        string::encode(4, &self.encoding, buf);
        fixed32::encode(5, &self.step, buf);
        pb_bytes::encode(6, &self.data, buf);
        string::encode(7, &self.frame_id, buf);
        Ok(())
    }

    fn encoded_len(&self) -> Option<usize> {
        Some(self.body_len())
    }
}

/// The calibration of camera `name` (no distortion; `R` the identity, `P = [K | 0]`).
pub(crate) fn calibration(name: &str, k: &PinholeIntrinsics) -> CameraCalibration {
    CameraCalibration {
        timestamp: Some(Timestamp::new(0, 0)),
        frame_id: optical_frame(name),
        width: k.width,
        height: k.height,
        distortion_model: "plumb_bob".into(),
        d: vec![0.0; 5],
        k: k.k().to_vec(),
        r: vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        p: k.p().to_vec(),
    }
}

/// Bytes per point: x, y, z as `float32`.
const STRIDE: u32 = 12;

/// `foxglove.PointCloud` of one lidar's returns in `base_link`.
#[derive(Debug, Clone)]
pub(crate) struct LidarCloudMsg {
    timestamp: Timestamp,
    frame_id: String,
    pose: Pose,
    fields: Vec<PackedElementField>,
    data: Vec<u8>,
}

impl LidarCloudMsg {
    pub(crate) fn new(beams: usize) -> Self {
        let field = |name: &str, offset: u32| PackedElementField {
            name: name.into(),
            offset,
            r#type: NumericType::Float32 as i32,
        };
        Self {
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
            data: Vec::with_capacity(beams * STRIDE as usize),
        }
    }

    pub(crate) fn set(&mut self, timestamp: Timestamp, cloud: &PointCloudFrame<'_>) {
        self.timestamp = timestamp;
        self.data.clear();
        for p in cloud.points_body {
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
}

impl foxglove::Encode for LidarCloudMsg {
    type Error = foxglove::FoxgloveError;

    fn get_schema() -> Option<foxglove::Schema> {
        <foxglove::messages::PointCloud as foxglove::Encode>::get_schema()
    }

    fn get_message_encoding() -> String {
        "protobuf".to_string()
    }

    fn encode(&self, buf: &mut impl foxglove::bytes::BufMut) -> Result<(), Self::Error> {
        if self.body_len() > buf.remaining_mut() {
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
    use quadsim_core::SensorMount;

    use super::*;

    #[test]
    fn the_image_decodes_as_foxgloves_raw_image_with_the_depths() {
        let k = PinholeIntrinsics::from_horizontal_fov(3, 2, 1.0);
        let mut msg = DepthImageMsg::new("front", &k);
        let depth = [1.5f32, 2.0, f32::INFINITY, f32::NAN, 0.25, 7.0];
        let mount = SensorMount::default();
        msg.set(
            Timestamp::new(2, 5),
            &DepthImageFrame {
                name: "front",
                time_s: 2.0,
                intrinsics: &k,
                mount: &mount,
                depth_m: &depth,
            },
        );
        let mut buf = Vec::new();
        msg.encode(&mut buf).unwrap();
        assert_eq!(Some(buf.len()), msg.encoded_len());
        let decoded = foxglove::messages::RawImage::decode(&*buf).unwrap();
        assert_eq!(decoded.frame_id, "front_optical");
        assert_eq!((decoded.width, decoded.height, decoded.step), (3, 2, 12));
        assert_eq!(decoded.encoding, "32FC1");
        let back: Vec<f32> = decoded
            .data
            .chunks(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(back[..3], depth[..3]);
        assert!(back[3].is_nan());
        assert_eq!(back[4..], depth[4..]);
    }

    #[test]
    fn the_cloud_decodes_with_its_points_in_base_link() {
        let mut msg = LidarCloudMsg::new(4);
        let mount = SensorMount::default();
        let points = [[1.0f32, 2.0, 3.0], [-4.0, 0.5, 0.0]];
        msg.set(
            Timestamp::new(1, 0),
            &PointCloudFrame {
                name: "top",
                time_s: 1.0,
                mount: &mount,
                points_body: &points,
            },
        );
        let mut buf = Vec::new();
        msg.encode(&mut buf).unwrap();
        let decoded = foxglove::messages::PointCloud::decode(&*buf).unwrap();
        assert_eq!(decoded.frame_id, "base_link");
        assert_eq!(decoded.data.len(), 24);
        let y1 = f32::from_le_bytes(decoded.data[16..20].try_into().unwrap());
        assert_eq!(y1, 0.5);
    }
}
