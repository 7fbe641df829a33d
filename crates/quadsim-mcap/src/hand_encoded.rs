//! [`hand_encoded!`]: `foxglove::Encode` for a message quadsim encodes field by field (its data in
//! a buffer it keeps, not the SDK's `bytes::Bytes`) against one of Foxglove's schemas.

/// Implements `foxglove::Encode` for `$ty` under the schema of Foxglove's `$schema`, from the
/// type's own `body_len(&self) -> usize` and `encode_fields(&self, buf)`.
macro_rules! hand_encoded {
    ($ty:ty, $schema:ty) => {
        impl foxglove::Encode for $ty {
            type Error = foxglove::FoxgloveError;

            fn get_schema() -> Option<foxglove::Schema> {
                <$schema as foxglove::Encode>::get_schema()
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
                self.encode_fields(buf);
                Ok(())
            }

            fn encoded_len(&self) -> Option<usize> {
                Some(self.body_len())
            }
        }
    };
}

pub(crate) use hand_encoded;
