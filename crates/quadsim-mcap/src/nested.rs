//! The nested messages of quadsim's channels (`Vec3`, `Quat`, `TrueVsEstimated`, `NamedValue`)
//! as protobuf fields, written without allocating.
//!
//! The Foxglove SDK's `#[derive(Encode)]` (0.30) writes a nested struct through a temporary
//! `Vec` (one allocation per nested message: some forty per logged step) and leaves its length
//! prefix out of `encoded_len`. These hand-written impls give the same schema (a message nested
//! in the one that uses it, fields numbered in order, `Option` fields proto3 `optional`) and write
//! the length prefix and the fields straight into the output. The proposal for the SDK is in
//! `docs/upstream/foxglove-sdk.md`.
//!
//! A message of `f32` fields only (`Vec3`, `Quat`, most of a logged step) has a fixed size, so its
//! key, length and fields are assembled on the stack and written with one `put_slice`
//! ([`nested_f32_message!`]), instead of a varint call per key and a write per field: the same
//! bytes (see the golden test in `messages.rs`).

use foxglove::prost_types::field_descriptor_proto::Label;
use foxglove::prost_types::{DescriptorProto, FieldDescriptorProto, OneofDescriptorProto};
use foxglove::protobuf::ProtobufField;

/// Whether the Rust type of a field is an `Option` (proto3 `optional`).
pub(crate) trait Presence {
    /// True for `Option<T>`.
    const OPTIONAL: bool;
}

impl<T> Presence for Option<T> {
    const OPTIONAL: bool = true;
}

macro_rules! not_optional {
    ($($t:ty),*) => { $(impl Presence for $t { const OPTIONAL: bool = false; })* };
}
not_optional!(f32, f64, String);

/// The descriptor of field `number` named `name` of Rust type `T`, appended to `message`.
pub(crate) fn add_field<T: ProtobufField + Presence>(
    message: &mut DescriptorProto,
    name: &str,
    number: i32,
) {
    let mut field = FieldDescriptorProto {
        name: Some(name.into()),
        number: Some(number),
        label: Some(if T::repeating() {
            Label::Repeated
        } else {
            Label::Optional
        } as i32),
        r#type: Some(T::field_type() as i32),
        type_name: T::type_name(),
        ..FieldDescriptorProto::default()
    };
    if T::OPTIONAL {
        field.proto3_optional = Some(true);
        field.oneof_index = Some(message.oneof_decl.len() as i32);
        message.oneof_decl.push(OneofDescriptorProto {
            name: Some(format!("_{name}")),
            ..OneofDescriptorProto::default()
        });
    }
    if let Some(nested) = T::message_descriptor()
        && !message.nested_type.iter().any(|n| n.name == nested.name)
    {
        message.nested_type.push(nested);
    }
    message.field.push(field);
}

/// The field type, wire type and type name of the nested message `$name` (inside its
/// `ProtobufField` impl).
macro_rules! message_kind {
    ($name:ident) => {
        fn field_type() -> ::foxglove::prost_types::field_descriptor_proto::Type {
            ::foxglove::prost_types::field_descriptor_proto::Type::Message
        }

        fn wire_type() -> u32 {
            2
        }

        fn type_name() -> Option<String> {
            Some(stringify!($name).to_string())
        }
    };
}

pub(crate) use message_kind;

/// An empty descriptor of the message `name`, for its fields to be added to.
pub(crate) fn empty_descriptor(name: &str) -> DescriptorProto {
    DescriptorProto {
        name: Some(name.to_string()),
        ..DescriptorProto::default()
    }
}

/// `ProtobufField` for a struct of named fields, numbered from 1 in the order given.
macro_rules! nested_message {
    ($name:ident { $($field:ident: $ty:ty),* $(,)? }) => {
        impl $name {
            fn body_len(&self) -> usize {
                let mut n = 0u32;
                let mut len = 0;
                $(
                    n += 1;
                    len += ::foxglove::protobuf::ProtobufField::encoded_len_tagged(&self.$field, n);
                )*
                let _ = n;
                len
            }
        }

        impl $crate::nested::Presence for $name {
            const OPTIONAL: bool = false;
        }

        impl ::foxglove::protobuf::ProtobufField for $name {
            $crate::nested::message_kind!($name);

            fn write(&self, out: &mut impl ::foxglove::bytes::BufMut) {
                ::foxglove::protobuf::encode_varint(self.body_len() as u64, out);
                let mut n = 0u32;
                $(
                    n += 1;
                    ::foxglove::protobuf::ProtobufField::write_tagged(&self.$field, n, out);
                )*
                let _ = n;
            }

            fn message_descriptor() -> Option<::foxglove::prost_types::DescriptorProto> {
                let mut message = $crate::nested::empty_descriptor(stringify!($name));
                let mut n = 0;
                $(
                    n += 1;
                    $crate::nested::add_field::<$ty>(&mut message, stringify!($field), n);
                )*
                let _ = n;
                Some(message)
            }

            fn file_descriptors() -> Vec<foxglove::prost_types::FileDescriptorProto> {
                let mut files = Vec::new();
                $( files.extend(<$ty as ::foxglove::protobuf::ProtobufField>::file_descriptors()); )*
                files
            }

            fn encoded_len(&self) -> usize {
                let body = self.body_len();
                ::foxglove::protobuf::encoded_len_varint(body as u64) + body
            }
        }
    };
}

pub(crate) use nested_message;

/// The key byte of field `number` (1–15) with wire type 5 (32-bit).
pub(crate) const fn f32_key(number: usize) -> u8 {
    ((number << 3) | 5) as u8
}

/// [`nested_message!`] for a struct whose fields are all `f32` (numbered from 1 in the order
/// given, at most 15): a fixed-size body of a one-byte key and four bytes per field.
macro_rules! nested_f32_message {
    ($name:ident { $($field:ident),* $(,)? }) => {
        impl $name {
            /// Bytes of the body: five per field.
            const BODY_LEN: usize = 5 * [$(stringify!($field)),*].len();

            /// The body (keys and values) into `out`, from `out[0]` on (`BODY_LEN` bytes).
            #[inline(always)]
            fn put_body(&self, out: &mut [u8]) {
                let mut at = 0;
                $(
                    out[at] = $crate::nested::f32_key(at / 5 + 1);
                    out[at + 1..at + 5].copy_from_slice(&self.$field.to_le_bytes());
                    at += 5;
                )*
                let _ = at;
            }
        }

        impl $crate::nested::Presence for $name {
            const OPTIONAL: bool = false;
        }

        impl ::foxglove::protobuf::ProtobufField for $name {
            $crate::nested::message_kind!($name);

            fn write(&self, out: &mut impl ::foxglove::bytes::BufMut) {
                let mut b = [0u8; 1 + Self::BODY_LEN];
                b[0] = Self::BODY_LEN as u8;
                self.put_body(&mut b[1..]);
                out.put_slice(&b);
            }

            fn write_tagged(&self, field_number: u32, out: &mut impl ::foxglove::bytes::BufMut) {
                if field_number < 16 {
                    let mut b = [0u8; 2 + Self::BODY_LEN];
                    b[0] = ((field_number << 3) | 2) as u8;
                    b[1] = Self::BODY_LEN as u8;
                    self.put_body(&mut b[2..]);
                    out.put_slice(&b);
                } else {
                    ::foxglove::protobuf::encode_varint(u64::from((field_number << 3) | 2), out);
                    self.write(out);
                }
            }

            fn message_descriptor() -> Option<::foxglove::prost_types::DescriptorProto> {
                let mut message = $crate::nested::empty_descriptor(stringify!($name));
                let mut n = 0;
                $(
                    n += 1;
                    $crate::nested::add_field::<f32>(&mut message, stringify!($field), n);
                )*
                let _ = n;
                Some(message)
            }

            fn file_descriptors() -> Vec<foxglove::prost_types::FileDescriptorProto> {
                let mut files = Vec::new();
                $(
                    let _ = stringify!($field);
                    files.extend(<f32 as ::foxglove::protobuf::ProtobufField>::file_descriptors());
                )*
                files
            }

            fn encoded_len(&self) -> usize {
                1 + Self::BODY_LEN
            }

            fn encoded_len_tagged(&self, field_number: u32) -> usize {
                ::foxglove::protobuf::encoded_len_varint(u64::from((field_number << 3) | 2))
                    + 1
                    + Self::BODY_LEN
            }
        }
    };
}

pub(crate) use nested_f32_message;
