//! A protobuf message of any schema carried in a log, decoded into the JSON value the readers
//! share with logs of the JSON format: field names as in the schema, `google.protobuf.Timestamp`
//! and `Duration` as `{sec, nsec}` (Foxglove's JSON form), enums as numbers, absent optional
//! fields as `null`, non-finite numbers as the strings `"NaN"`, `"inf"`, `"-inf"`.

use prost_reflect::{DescriptorPool, DynamicMessage, MessageDescriptor, ReflectMessage, Value};
use serde_json::{Map, Number, Value as Json};

/// The message type `schema_name` of a `FileDescriptorSet` (a protobuf schema record).
pub(crate) fn descriptor(schema_name: &str, data: &[u8]) -> Result<MessageDescriptor, String> {
    let pool = DescriptorPool::decode(data).map_err(|e| format!("schema {schema_name}: {e}"))?;
    pool.get_message_by_name(schema_name)
        .ok_or_else(|| format!("schema {schema_name}: no message of that name in its descriptors"))
}

/// Decodes `data` as `descriptor` into JSON.
pub(crate) fn to_json(descriptor: &MessageDescriptor, data: &[u8]) -> Result<Json, String> {
    let message = DynamicMessage::decode(descriptor.clone(), data).map_err(|e| e.to_string())?;
    Ok(message_json(&message))
}

fn message_json(m: &DynamicMessage) -> Json {
    let d = m.descriptor();
    if matches!(
        d.full_name(),
        "google.protobuf.Timestamp" | "google.protobuf.Duration"
    ) {
        let get = |name: &str| match m.get_field_by_name(name).as_deref() {
            Some(Value::I64(v)) => *v,
            Some(Value::I32(v)) => i64::from(*v),
            _ => 0,
        };
        let mut o = Map::new();
        o.insert("sec".into(), Json::from(get("seconds")));
        o.insert("nsec".into(), Json::from(get("nanos")));
        return Json::Object(o);
    }
    let mut o = Map::new();
    for field in d.fields() {
        let value = if field.supports_presence() && !m.has_field(&field) {
            Json::Null
        } else {
            value_json(&m.get_field(&field))
        };
        o.insert(field.name().to_string(), value);
    }
    Json::Object(o)
}

fn float_json(v: f64) -> Json {
    match Number::from_f64(v) {
        Some(n) => Json::Number(n),
        None if v.is_nan() => Json::String("NaN".into()),
        None if v > 0.0 => Json::String("inf".into()),
        None => Json::String("-inf".into()),
    }
}

fn value_json(v: &Value) -> Json {
    match v {
        Value::Bool(b) => Json::Bool(*b),
        Value::I32(x) => Json::from(*x),
        Value::I64(x) => Json::from(*x),
        Value::U32(x) => Json::from(*x),
        Value::U64(x) => Json::from(*x),
        Value::F32(x) => float_json(f64::from(*x)),
        Value::F64(x) => float_json(*x),
        Value::String(s) => Json::String(s.clone()),
        Value::Bytes(b) => Json::Array(b.iter().map(|&x| Json::from(x)).collect()),
        Value::EnumNumber(n) => Json::from(*n),
        Value::Message(m) => message_json(m),
        Value::List(items) => Json::Array(items.iter().map(value_json).collect()),
        Value::Map(entries) => Json::Object(
            entries
                .iter()
                .map(|(k, v)| (map_key(k), value_json(v)))
                .collect(),
        ),
    }
}

fn map_key(k: &prost_reflect::MapKey) -> String {
    use prost_reflect::MapKey;
    match k {
        MapKey::Bool(b) => b.to_string(),
        MapKey::I32(x) => x.to_string(),
        MapKey::I64(x) => x.to_string(),
        MapKey::U32(x) => x.to_string(),
        MapKey::U64(x) => x.to_string(),
        MapKey::String(s) => s.clone(),
    }
}
