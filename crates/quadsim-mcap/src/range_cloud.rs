//! `/ranges/points`: the range finder's beams as a `foxglove.PointCloud` in `base_link` (one
//! point per beam, its direction times its reading: a beam that hits nothing reads the maximum
//! range), so that Foxglove's 3-D panel draws what the vehicle senses.

use foxglove::messages::Timestamp;

use crate::body_cloud::BodyCloud;

/// The range finder's cloud, kept and rewritten at every record.
#[derive(Debug, Clone)]
pub(crate) struct RangeCloud {
    directions_body: Vec<[f64; 3]>,
    cloud: BodyCloud,
}

impl RangeCloud {
    /// The cloud of beams along `directions_body` (unit vectors, body frame), in `body_frame`.
    pub(crate) fn new(body_frame: String, directions_body: &[[f64; 3]]) -> Self {
        Self {
            directions_body: directions_body.to_vec(),
            cloud: BodyCloud::new(body_frame, directions_body.len()),
        }
    }

    /// The points of `ranges_m` (one per beam, m) at `timestamp`.
    pub(crate) fn set(&mut self, timestamp: Timestamp, ranges_m: &[f64]) -> &BodyCloud {
        let points = self
            .directions_body
            .iter()
            .zip(ranges_m)
            .map(|(d, r)| d.map(|c| (c * r) as f32));
        self.cloud.set(timestamp, points);
        &self.cloud
    }
}

#[cfg(test)]
mod tests {
    use foxglove::Encode;
    use prost::Message;

    use super::*;

    #[test]
    fn the_cloud_decodes_as_foxgloves_point_cloud_with_one_point_per_beam() {
        let mut cloud = RangeCloud::new(
            crate::channels::BODY_FRAME.into(),
            &[[1.0, 0.0, 0.0], [0.0, 0.0, -1.0]],
        );
        let msg = cloud.set(Timestamp::new(3, 500), &[2.5, 0.75]);
        let mut buf = Vec::new();
        msg.encode(&mut buf).unwrap();
        assert_eq!(Some(buf.len()), msg.encoded_len());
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
