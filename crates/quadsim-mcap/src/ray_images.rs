//! A depth camera's messages, kept and rewritten at every image: the image as
//! `foxglove.RawImage` (`32FC1`, metres along the optical axis) and its
//! `foxglove.CameraCalibration` (a lidar's scan is a [`crate::body_cloud::BodyCloud`]).
//!
//! The image is encoded by hand with prost's field encoders against Foxglove's own schema (as
//! the point clouds are): the SDK's `RawImage` holds its pixels as `bytes::Bytes`, a new
//! allocation per message; this keeps one buffer and rewrites it.

use foxglove::messages::{CameraCalibration, Timestamp};
use prost::encoding::{bytes as pb_bytes, fixed32, message, string};
use quadsim_core::{DepthImageFrame, PinholeIntrinsics};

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
    /// The image of a camera of intrinsics `k` in its optical frame `frame_id`.
    pub(crate) fn new(frame_id: String, k: &PinholeIntrinsics) -> Self {
        Self {
            timestamp: Timestamp::new(0, 0),
            frame_id,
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

    fn encode_fields(&self, buf: &mut impl foxglove::bytes::BufMut) {
        message::encode(1, &self.timestamp, buf);
        fixed32::encode(2, &self.width, buf);
        fixed32::encode(3, &self.height, buf);
        string::encode(4, &self.encoding, buf);
        fixed32::encode(5, &self.step, buf);
        pb_bytes::encode(6, &self.data, buf);
        string::encode(7, &self.frame_id, buf);
    }
}

crate::hand_encoded::hand_encoded!(DepthImageMsg, foxglove::messages::RawImage);

/// The calibration of a camera of intrinsics `k` in its optical frame `frame_id` (no
/// distortion; `R` the identity, `P = [K | 0]`).
pub(crate) fn calibration(frame_id: String, k: &PinholeIntrinsics) -> CameraCalibration {
    CameraCalibration {
        timestamp: Some(Timestamp::new(0, 0)),
        frame_id,
        width: k.width,
        height: k.height,
        distortion_model: "plumb_bob".into(),
        d: vec![0.0; 5],
        k: k.k().to_vec(),
        r: vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        p: k.p().to_vec(),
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
        let mut msg = DepthImageMsg::new(optical_frame("front"), &k);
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
}
