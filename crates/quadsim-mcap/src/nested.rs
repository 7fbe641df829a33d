//! The nested messages of quadsim's channels (`Vec3`, `Quat`, `TrueVsEstimated`, `NamedValue`)
//! as protobuf fields, written without allocating.
//!
//! The Foxglove SDK's `#[derive(Encode)]` (0.30) writes a nested struct through a temporary
//! `Vec` (one allocation per nested message: some forty per logged step) and leaves its length
//! prefix out of `encoded_len`. These hand-written impls give the same schema (a message nested
//! in the one that uses it, fields numbered in order, `Option` fields proto3 `optional`) and write
//! the length prefix and the fields straight into the output. The proposal for the SDK is in
//! `docs/foxglove-sdk-proposal.md`.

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
            fn field_type() -> ::foxglove::prost_types::field_descriptor_proto::Type {
                ::foxglove::prost_types::field_descriptor_proto::Type::Message
            }

            fn wire_type() -> u32 {
                2
            }

            fn write(&self, out: &mut impl ::foxglove::bytes::BufMut) {
                ::foxglove::protobuf::encode_varint(self.body_len() as u64, out);
                let mut n = 0u32;
                $(
                    n += 1;
                    ::foxglove::protobuf::ProtobufField::write_tagged(&self.$field, n, out);
                )*
                let _ = n;
            }

            fn type_name() -> Option<String> {
                Some(stringify!($name).to_string())
            }

            fn message_descriptor() -> Option<::foxglove::prost_types::DescriptorProto> {
                let mut message = ::foxglove::prost_types::DescriptorProto {
                    name: Some(stringify!($name).to_string()),
                    ..::foxglove::prost_types::DescriptorProto::default()
                };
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
