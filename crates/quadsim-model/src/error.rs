use std::path::PathBuf;

/// Why a vehicle description could not be loaded. Every variant names the file; those about an
/// element name it and, where it applies, the allowed range.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The file could not be read.
    #[error("{file}: cannot read the file: {source}")]
    Io {
        /// The file.
        file: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Not well-formed XML.
    #[error("{file}:{line}:{column}: malformed XML: {message}")]
    Xml {
        /// The file.
        file: PathBuf,
        /// Line, 1-based.
        line: u32,
        /// Column, 1-based.
        column: u32,
        /// What the XML parser said.
        message: String,
    },
    /// Well-formed XML that urdf-rs rejects.
    #[error("{file}: not a valid URDF: {message}")]
    Urdf {
        /// The file.
        file: PathBuf,
        /// What urdf-rs said.
        message: String,
    },
    /// A link that carries the vehicle's mass has no `<inertial>` element.
    #[error(
        "{file}:{line}: <link name=\"{link}\"> has no <inertial>: quadsim takes the vehicle's mass and \
         inertia from <inertial> (a missing one would silently mean mass 0)"
    )]
    MissingInertial {
        /// The file.
        file: PathBuf,
        /// Line of the link element.
        line: u32,
        /// The link's name.
        link: String,
    },
    /// A required element or attribute is missing.
    #[error("{file}:{line}: <{element}> needs {what}")]
    Missing {
        /// The file.
        file: PathBuf,
        /// Line of the element.
        line: u32,
        /// The element.
        element: String,
        /// What it needs (attribute and expected form).
        what: String,
    },
    /// A number that is NaN or infinite.
    #[error("{file}:{line}: <{element}> {attribute}=\"{value}\": not a finite number")]
    NonFinite {
        /// The file.
        file: PathBuf,
        /// Line of the element.
        line: u32,
        /// The element.
        element: String,
        /// The attribute.
        attribute: String,
        /// The text found.
        value: String,
    },
    /// An attribute's value is outside what physics allows.
    #[error("{file}:{line}: <{element}> {attribute}=\"{value}\": out of range; allowed: {allowed}")]
    OutOfRange {
        /// The file.
        file: PathBuf,
        /// Line of the element.
        line: u32,
        /// The element.
        element: String,
        /// The attribute.
        attribute: String,
        /// The text found.
        value: String,
        /// The allowed range, in words.
        allowed: String,
    },
    /// The inertia tensor is not positive definite or breaks the triangle inequality.
    #[error(
        "{file}:{line}: <link name=\"{link}\"> <inertia>: principal moments {moments:?} kg·m² {problem}; \
         allowed: all moments > 0 and each at most the sum of the other two"
    )]
    InvalidInertia {
        /// The file.
        file: PathBuf,
        /// Line of the inertia element.
        line: u32,
        /// The link.
        link: String,
        /// The principal moments, ascending.
        moments: [f64; 3],
        /// What is wrong with them.
        problem: &'static str,
    },
    /// Neither a `<quadsim>` extension nor gym-pybullet-drones `<properties>` with rotors.
    #[error(
        "{file}: no rotors: add a <quadsim> element with <rotor> children (models/README.md), or \
         gym-pybullet-drones <properties> with prop0_link.. links"
    )]
    NoRotors {
        /// The file.
        file: PathBuf,
    },
    /// More rotors than quadsim supports.
    #[error("{file}: {count} rotors; allowed: 1 to {max}")]
    TooManyRotors {
        /// The file.
        file: PathBuf,
        /// How many were found.
        count: usize,
        /// The largest number supported.
        max: usize,
    },
    /// The rotors cannot make independent thrust, roll, pitch and yaw torques.
    #[error(
        "{file}: <{element}>: the rotors cannot produce independent thrust, roll, pitch and yaw \
         torques ({weakest} is not controllable); allowed: a layout whose allocation matrix has rank 4 \
         (check rotor positions and spin directions)"
    )]
    Uncontrollable {
        /// The file.
        file: PathBuf,
        /// The element that declares the rotors.
        element: String,
        /// The wrench direction that cannot be produced, in words.
        weakest: String,
    },
    /// A vehicle assembled in code ([`crate::VehicleModel::new`], `with_rotors`, `with_mass`)
    /// whose rotors cannot make independent thrust, roll, pitch and yaw torques, or are too many.
    #[error("vehicle `{vehicle}`: {reason}")]
    Invalid {
        /// The vehicle's name.
        vehicle: String,
        /// What is wrong, and what is allowed.
        reason: String,
    },
}
