//! The typed readers of scene files. A [`Field`] is one TOML value with its key path; a
//! [`Section`] is a table whose keys have been checked, possibly absent (then every key takes
//! its default). Every reader returns the value or an error that names the key.

use std::path::Path;

use glam::{DVec3, Vec3};
use toml::{Table, Value};

use super::{Result, TOP};
use crate::Error;

/// What every error needs: the file it is about.
pub(super) struct Context<'a> {
    pub(super) file: &'a Path,
    pub(super) base_dir: &'a Path,
}

impl Context<'_> {
    pub(super) fn error(&self, key: impl Into<String>, message: impl Into<String>) -> Error {
        Error::Scene { file: self.file.into(), key: key.into(), message: message.into() }
    }
}

/// A value and where it is, e.g. `[[object]] #1.material.kd`.
pub(super) struct Field<'a> {
    pub(super) cx: &'a Context<'a>,
    pub(super) path: String,
    pub(super) value: &'a Value,
}

/// The accepted values of a number.
#[derive(Clone, Copy)]
pub(super) enum Range {
    Any,
    NonNegative,
    Positive,
    NonZero,
    Unit,
    FieldOfView,
    /// Greater than another key's value (named for the message).
    Above(&'static str, f64),
}

impl Range {
    pub(super) fn contains(self, x: f64) -> bool {
        match self {
            Range::Any => true,
            Range::NonNegative => x >= 0.0,
            Range::Positive => x > 0.0,
            Range::NonZero => x != 0.0,
            Range::Unit => (0.0..=1.0).contains(&x),
            Range::FieldOfView => x > 0.0 && x < 180.0,
            Range::Above(_, low) => x > low,
        }
    }

    pub(super) fn expected(self) -> String {
        match self {
            Range::Any => "a number".into(),
            Range::NonNegative => "a number >= 0".into(),
            Range::Positive => "a number > 0".into(),
            Range::NonZero => "a non-zero number".into(),
            Range::Unit => "a number in [0, 1]".into(),
            Range::FieldOfView => "a number in (0, 180)".into(),
            Range::Above(name, low) => format!("a number greater than {name} ({})", show(low)),
        }
    }
}

impl<'a> Field<'a> {
    pub(super) fn error(&self, message: impl Into<String>) -> Error {
        self.cx.error(self.path.as_str(), message)
    }

    /// "expected {what}, got {the value's type}".
    pub(super) fn type_error(&self, what: &str) -> Error {
        self.error(format!("expected {what}, got {}", describe(self.value)))
    }

    pub(super) fn number(&self, range: Range) -> Result<f64> {
        let x = match *self.value {
            Value::Integer(i) => i as f64,
            Value::Float(x) => x,
            _ => return Err(self.type_error("a number")),
        };
        if !x.is_finite() {
            return Err(self.error(format!("must be finite, got {}", show(x))));
        }
        // Everything ends up in the pipeline's f32; beyond this it would be infinite there.
        if x.abs() > f64::from(f32::MAX) {
            return Err(self.error(format!("too large for a 32-bit float (at most 3.4e38), got {}", show(x))));
        }
        if !range.contains(x) {
            return Err(self.error(format!("expected {}, got {}", range.expected(), show(x))));
        }
        Ok(x)
    }

    pub(super) fn number_f32(&self, range: Range) -> Result<f32> {
        self.number(range).map(|x| x as f32)
    }

    pub(super) fn integer(&self) -> Result<i64> {
        match *self.value {
            Value::Integer(i) => Ok(i),
            _ => Err(self.type_error("an integer")),
        }
    }

    pub(super) fn vec3(&self, range: Range) -> Result<DVec3> {
        let Value::Array(items) = self.value else { return Err(self.type_error("an array of 3 numbers")) };
        let [x, y, z] = items.as_slice() else { return Err(self.type_error("an array of 3 numbers")) };
        let element = |i: usize, value| Field { cx: self.cx, path: format!("{}[{i}]", self.path), value }.number(range);
        Ok(DVec3::new(element(0, x)?, element(1, y)?, element(2, z)?))
    }

    pub(super) fn vec3_f32(&self, range: Range) -> Result<Vec3> {
        self.vec3(range).map(|v| v.as_vec3())
    }

    /// A non-zero vector, normalised; `what` names it in the error ("axis", "direction").
    pub(super) fn unit_vector(&self, what: &str) -> Result<DVec3> {
        let v = self.vec3(Range::Any)?;
        // `try_normalize` also refuses vectors so short that their length underflows.
        v.try_normalize().ok_or_else(|| self.error(format!("expected a non-zero {what}, got {}", show_vec(v))))
    }

    /// A unit direction in `f32`.
    pub(super) fn direction(&self) -> Result<Vec3> {
        self.unit_vector("direction").map(|d| d.as_vec3())
    }

    pub(super) fn boolean(&self) -> Result<bool> {
        self.value.as_bool().ok_or_else(|| self.type_error("true or false"))
    }

    /// One of an enum's names (`NAMES` of the `zpipe` enums).
    pub(super) fn choice<T: Copy>(&self, names: &[(&'static str, T)]) -> Result<T> {
        let found = self.value.as_str().and_then(|s| names.iter().find(|(name, _)| *name == s));
        found.map(|&(_, value)| value).ok_or_else(|| {
            let list: Vec<String> = names.iter().map(|(name, _)| format!("{name:?}")).collect();
            self.type_error(&format!("one of {}", list.join(", ")))
        })
    }

    /// A table whose keys are all in `allowed`.
    pub(super) fn table(&self, allowed: &[&str]) -> Result<Section<'a>> {
        let Value::Table(table) = self.value else { return Err(self.type_error("a table")) };
        if let Some((key, value)) = table.iter().find(|(key, _)| !allowed.contains(&key.as_str())) {
            let kind = if value.is_table() { "table" } else { "key" };
            return Err(self.error(format!("unknown {kind} {key:?} (allowed: {})", allowed.join(", "))));
        }
        Ok(Section { cx: self.cx, path: self.path.clone(), table: Some(table) })
    }
}

/// A checked table, or an absent one.
pub(super) struct Section<'a> {
    pub(super) cx: &'a Context<'a>,
    pub(super) path: String,
    pub(super) table: Option<&'a Table>,
}

impl<'a> Section<'a> {
    /// The path of `key` in this table; top-level keys are the tables `[key]`.
    pub(super) fn key_path(&self, key: &str) -> String {
        if self.path == TOP { format!("[{key}]") } else { format!("{}.{key}", self.path) }
    }

    pub(super) fn field(&self, key: &str) -> Option<Field<'a>> {
        let value = self.table?.get(key)?;
        Some(Field { cx: self.cx, path: self.key_path(key), value })
    }

    /// `key` read by `read`, or `default` when it is absent.
    pub(super) fn read<T>(&self, key: &str, default: T, read: impl FnOnce(&Field<'a>) -> Result<T>) -> Result<T> {
        self.field(key).map_or(Ok(default), |field| read(&field))
    }

    /// The sub-table `key`, empty when absent.
    pub(super) fn section(&self, key: &str, allowed: &[&str]) -> Result<Section<'a>> {
        match self.field(key) {
            Some(field) => field.table(allowed),
            None => Ok(Section { cx: self.cx, path: self.key_path(key), table: None }),
        }
    }

    /// The array of tables `[[key]]`, at most `max` of them; `None` when absent.
    pub(super) fn tables(&self, key: &str, allowed: &[&str], max: usize) -> Result<Option<Vec<Section<'a>>>> {
        let Some(field) = self.field(key) else { return Ok(None) };
        let path = format!("[[{key}]]");
        let items = match field.value {
            Value::Array(items) => items,
            Value::Table(_) => {
                return Err(self.cx.error(path, format!("write [[{key}]] (an array of tables), not [{key}]")));
            }
            other => return Err(self.cx.error(path, format!("expected an array of tables, got {}", describe(other)))),
        };
        if items.len() > max {
            return Err(self.cx.error(path, format!("expected at most {max} tables, got {}", items.len())));
        }
        let section = |(i, value)| Field { cx: self.cx, path: format!("{path} #{}", i + 1), value }.table(allowed);
        items.iter().enumerate().map(section).collect::<Result<_>>().map(Some)
    }
}

/// A value's type, and the value where it is short: `a float (700.5)`, `"phong"`.
pub(super) fn describe(value: &Value) -> String {
    match value {
        Value::String(s) => format!("{s:?}"),
        Value::Integer(i) => format!("an integer ({i})"),
        Value::Float(x) if x.is_nan() => "a float (nan)".into(),
        Value::Float(x) => format!("a float ({x:?})"),
        Value::Boolean(b) => format!("a boolean ({b})"),
        Value::Datetime(d) => format!("a date-time ({d})"),
        Value::Array(items) if items.len() == 1 => "an array of 1 element".into(),
        Value::Array(items) => format!("an array of {} elements", items.len()),
        Value::Table(_) => "a table".into(),
    }
}

/// A number as TOML would spell it, whole numbers without `.0`: `200`, `0.05`, `1e300`, `nan`.
pub(super) fn show(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    let s = format!("{x:?}");
    match s.strip_suffix(".0") {
        Some(whole) => whole.to_owned(),
        None => s,
    }
}

pub(super) fn show_vec(v: DVec3) -> String {
    format!("[{}, {}, {}]", show(v.x), show(v.y), show(v.z))
}
