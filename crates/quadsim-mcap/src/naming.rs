//! How one vehicle's topics and frames are named in a log: as they are in a run's log (`/tf`,
//! `/vehicle/state`, `base_link`), or under the vehicle's name in a swarm's (`/q0/vehicle/state`,
//! `q0/base_link`), where every vehicle shares `/tf`, `/log` (each event named by its vehicle:
//! `q0/quadsim.collision`), the `world` frame and the obstacles' `/scene/world`.

use crate::channels::{self, BODY_FRAME, ChannelSpec};

/// The names of one vehicle's topics and frames.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub(crate) struct Naming {
    /// `""` (a run's log) or `"<name>/"` (a vehicle of a swarm).
    prefix: String,
}

impl Naming {
    /// The names of a run's log, as they are.
    pub(crate) fn plain() -> Self {
        Self::default()
    }

    /// The names of vehicle `name` in a swarm's log.
    pub(crate) fn under(name: &str) -> Self {
        Self {
            prefix: format!("{name}/"),
        }
    }

    /// Whether the names are a run's own (no vehicle's prefix).
    pub(crate) fn is_plain(&self) -> bool {
        self.prefix.is_empty()
    }

    /// The vehicle's frame `frame` (`base_link`, `rotor_0`, a sensor's link): `q0/base_link`
    /// in a swarm. The `world` frame is everyone's and is never prefixed.
    pub(crate) fn frame(&self, frame: &str) -> String {
        if frame == channels::WORLD_FRAME {
            return frame.to_string();
        }
        format!("{}{frame}", self.prefix)
    }

    /// The name of an event of kind `kind` in `/log`: `quadsim.collision`, `q0/quadsim.collision`
    /// in a swarm.
    pub(crate) fn event(&self, kind: &str) -> String {
        format!("{}quadsim.{kind}", self.prefix)
    }

    /// The vehicle's body frame.
    pub(crate) fn body(&self) -> String {
        self.frame(BODY_FRAME)
    }

    /// The channel `spec` of this vehicle: `/q0/vehicle/state` in a swarm. `/tf` and `/log` are
    /// shared: every vehicle's frames are named apart, so one tree holds them all, and every
    /// event is named by its vehicle ([`Naming::event`]), so one panel shows the swarm's.
    pub(crate) fn channel(&self, spec: ChannelSpec) -> ChannelSpec {
        if self.is_plain() || spec.topic == channels::TF.topic || spec.topic == channels::LOG.topic
        {
            return spec;
        }
        spec.renamed(&format!("/{}{}", self.prefix, &spec.topic[1..]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_swarm_vehicle_has_its_own_topics_and_frames_but_shares_tf_and_world() {
        let q0 = Naming::under("q0");
        assert_eq!(q0.channel(channels::STATE).topic, "/q0/vehicle/state");
        assert_eq!(q0.channel(channels::STATE).schema_name, "quadsim.State");
        assert_eq!(q0.channel(channels::TF).topic, "/tf");
        assert_eq!(q0.channel(channels::LOG).topic, "/log");
        assert_eq!(q0.event("outcome"), "q0/quadsim.outcome");
        assert_eq!(q0.body(), "q0/base_link");
        assert_eq!(q0.frame("world"), "world");
        let plain = Naming::plain();
        assert_eq!(plain.channel(channels::STATE).topic, "/vehicle/state");
        assert_eq!(plain.body(), "base_link");
    }
}
