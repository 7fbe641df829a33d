//! Fixed-size covariance matrices (`float64[9]`, `float64[36]`), row-major as ROS has them: CDR
//! writes a fixed array's elements without a length, as serde's tuple.

use serde::de::{Deserializer, Error as _, SeqAccess, Visitor};
use serde::ser::{SerializeTuple, Serializer};
use serde::{Deserialize, Serialize};

macro_rules! covariance {
    ($name:ident, $side:literal, $len:literal) => {
        #[doc = concat!("A ", stringify!($side), " × ", stringify!($side), " covariance, row-major (`float64[", stringify!($len), "]`).")]
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct $name(pub [f64; $len]);

        impl Default for $name {
            fn default() -> Self {
                Self([0.0; $len])
            }
        }

        impl $name {
            /// Unknown, as ROS marks it: `-1` in the first element, zeros elsewhere.
            pub fn unknown() -> Self {
                let mut c = [0.0; $len];
                c[0] = -1.0;
                Self(c)
            }

            /// A diagonal covariance of these variances.
            pub fn diagonal(variances: [f64; $side]) -> Self {
                let mut c = [0.0; $len];
                for (i, v) in variances.iter().enumerate() {
                    c[i * ($side + 1)] = *v;
                }
                Self(c)
            }
        }

        impl Serialize for $name {
            fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                let mut t = serializer.serialize_tuple($len)?;
                for x in &self.0 {
                    t.serialize_element(x)?;
                }
                t.end()
            }
        }

        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
                struct ArrayVisitor;
                impl<'de> Visitor<'de> for ArrayVisitor {
                    type Value = $name;
                    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                        write!(f, "{} float64", $len)
                    }
                    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<$name, A::Error> {
                        let mut c = [0.0; $len];
                        for (i, x) in c.iter_mut().enumerate() {
                            *x = seq
                                .next_element()?
                                .ok_or_else(|| A::Error::invalid_length(i, &self))?;
                        }
                        Ok($name(c))
                    }
                }
                deserializer.deserialize_tuple($len, ArrayVisitor)
            }
        }
    };
}

covariance!(Covariance3, 3, 9);
covariance!(Covariance6, 6, 36);
