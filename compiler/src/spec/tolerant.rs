//! Containers that keep going when one element is bad: [`Tolerant`] and [`NamedMap`].
//!
//! Deserialized by [`super::de`], a `Tolerant<T>` whose `T` fails is recorded as a
//! diagnostic and becomes [`Tolerant::Invalid`]; validation then skips it (its error is
//! already reported). With any other deserializer the error propagates as usual. In the
//! JSON Schema both are transparent: `Tolerant<T>` is `T`, `NamedMap<T>` an object of `T`.

use std::borrow::Cow;
use std::fmt;
use std::marker::PhantomData;

use schemars::{JsonSchema, Schema, SchemaGenerator};
use serde::de::{self, Deserialize, Deserializer, MapAccess, Visitor};

use super::de::{REPORTED, TOLERANT};

/// A value, or the mark of one that failed to deserialize (and was reported).
#[derive(Clone, Debug, PartialEq)]
pub enum Tolerant<T> {
    /// Deserialized.
    Valid(T),
    /// Failed; the diagnostic is in the collector.
    Invalid,
}

impl<T> Tolerant<T> {
    /// The value, if valid.
    pub fn valid(&self) -> Option<&T> {
        match self {
            Tolerant::Valid(v) => Some(v),
            Tolerant::Invalid => None,
        }
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Tolerant<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = Tolerant<T>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a value")
            }
            fn visit_newtype_struct<D: Deserializer<'de>>(
                self,
                d: D,
            ) -> Result<Self::Value, D::Error> {
                match T::deserialize(d) {
                    Ok(v) => Ok(Tolerant::Valid(v)),
                    Err(e) if e.to_string() == REPORTED => Ok(Tolerant::Invalid),
                    Err(e) => Err(e),
                }
            }
        }
        deserializer.deserialize_newtype_struct(TOLERANT, V(PhantomData))
    }
}

impl<T: JsonSchema> JsonSchema for Tolerant<T> {
    fn inline_schema() -> bool {
        T::inline_schema()
    }
    fn schema_name() -> Cow<'static, str> {
        T::schema_name()
    }
    fn schema_id() -> Cow<'static, str> {
        T::schema_id()
    }
    fn json_schema(generator: &mut SchemaGenerator) -> Schema {
        T::json_schema(generator)
    }
}

/// A mapping of names to items, in file order; each item is [`Tolerant`].
#[derive(Clone, Debug, PartialEq)]
pub struct NamedMap<T>(pub Vec<(String, Tolerant<T>)>);

impl<T> Default for NamedMap<T> {
    fn default() -> Self {
        NamedMap(Vec::new())
    }
}

impl<T> NamedMap<T> {
    /// The valid items with their names, in file order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &T)> {
        self.0
            .iter()
            .filter_map(|(k, v)| v.valid().map(|v| (k.as_str(), v)))
    }

    /// All names (valid items or not), in file order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.0.iter().map(|(k, _)| k.as_str())
    }

    /// Whether there is no item.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for NamedMap<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = NamedMap<T>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a mapping of names to items")
            }
            fn visit_unit<E: de::Error>(self) -> Result<Self::Value, E> {
                Ok(NamedMap::default())
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut items = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    let value = map.next_value::<Tolerant<T>>()?;
                    items.push((key, value));
                }
                Ok(NamedMap(items))
            }
        }
        deserializer.deserialize_map(V(PhantomData))
    }
}

impl<T: JsonSchema> JsonSchema for NamedMap<T> {
    fn inline_schema() -> bool {
        true
    }
    fn schema_name() -> Cow<'static, str> {
        format!("Map_of_{}", T::schema_name()).into()
    }
    fn json_schema(generator: &mut SchemaGenerator) -> Schema {
        let value = generator.subschema_for::<T>();
        schemars::json_schema!({
            "type": "object",
            "additionalProperties": value,
        })
    }
}
