//! Values of every type of a [`Slave`]: the FMI 3.0 types beyond Float64, Int32 and Boolean
//! (Float32, Int8 ... UInt64, Binary), Strings of both versions, arrays, and values by
//! name (`--set`, parameters, the probes of the studies).
//!
//! Numbers travel as `f64` through the master (links, recordings, probes): Float32 and
//! every integer width convert exactly, up to 2^53 in magnitude for the 64-bit integers. A
//! 64-bit value beyond that is an error naming the variable, never a rounded number.
//! Setting converts back: an integer variable takes only an integral value in its type's
//! range, a Float32 the nearest `f32` of a value within its range.

use std::ffi::{CStr, CString, c_char};

use super::{Api, CHUNK, Slave};
use crate::model::{Kind, Type, Variable};
use crate::{Error, Status};

/// `f(buf)` with a buffer of `n` values: on the stack up to [`CHUNK`], else on the heap.
fn with_buf<T: Copy + Default, R>(n: usize, f: impl FnOnce(&mut [T]) -> R) -> R {
    if n <= CHUNK {
        let mut b = [T::default(); CHUNK];
        f(&mut b[..n])
    } else {
        f(&mut vec![T::default(); n])
    }
}

/// `x` as an integer type `T`, if `x` is integral and in its range.
fn integer<T: TryFrom<i128>>(x: f64) -> Option<T> {
    (x.is_finite() && x.fract() == 0.0 && x.abs() < 2f64.powi(120))
        .then(|| T::try_from(x as i128).ok())
        .flatten()
}

/// Read `fmi3Get<T>` into `out` as f64; a value that f64 cannot hold exactly (a 64-bit
/// integer beyond 2^53) is an error.
macro_rules! get_as_f64 {
    ($self:ident, $f:ident, $t:ty, $vrs:ident, $out:ident) => {
        with_buf::<$t, _>($out.len(), |buf| {
            let (p, n, v, m) = ($vrs.as_ptr(), $vrs.len(), buf.as_mut_ptr(), buf.len());
            let s = call_v3!($self, c => $f(c, p, n, v, m))?;
            for (k, (o, &x)) in $out.iter_mut().zip(buf.iter()).enumerate() {
                let y = x as f64;
                if y as i128 != x as i128 {
                    return Err($self.inexact(stringify!($f), $vrs, k, x.to_string()));
                }
                *o = y;
            }
            Ok(s)
        })
    };
}

/// Write `values` (f64) with `fmi3Set<T>`, each converted by `$conv` (None: not a value of
/// the type, an error naming the variable).
macro_rules! set_from_f64 {
    ($self:ident, $f:ident, $t:ty, $conv:expr, $vrs:ident, $values:ident) => {
        with_buf::<$t, _>($values.len(), |buf| {
            for (k, (b, &x)) in buf.iter_mut().zip($values).enumerate() {
                let conv: fn(f64) -> Option<$t> = $conv;
                *b = conv(x).ok_or_else(|| {
                    $self.not_a(stringify!($f), stringify!($t), $vrs, k, x)
                })?;
            }
            let (p, n, v, m) = ($vrs.as_ptr(), $vrs.len(), buf.as_ptr(), buf.len());
            call_v3!($self, c => $f(c, p, n, v, m))
        })
    };
}

impl Slave {
    /// Values of 3.0 variables `vrs`, all of type `ty` (numbers, Boolean as 0/1,
    /// Enumeration), as f64: one per scalar, every element of an array (`out.len()` in all).
    pub(super) fn get3(&self, ty: Type, vrs: &[u32], out: &mut [f64]) -> Result<Status, Error> {
        match ty {
            Type::Float64 => {
                let (p, n, v, m) = (vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len());
                call_v3!(self, c => fmi3GetFloat64(c, p, n, v, m))
            }
            Type::Float32 => with_buf::<f32, _>(out.len(), |buf| {
                let (p, n, v, m) = (vrs.as_ptr(), vrs.len(), buf.as_mut_ptr(), buf.len());
                let s = call_v3!(self, c => fmi3GetFloat32(c, p, n, v, m))?;
                for (o, &x) in out.iter_mut().zip(buf.iter()) {
                    *o = x.into();
                }
                Ok(s)
            }),
            Type::Int8 => get_as_f64!(self, fmi3GetInt8, i8, vrs, out),
            Type::UInt8 => get_as_f64!(self, fmi3GetUInt8, u8, vrs, out),
            Type::Int16 => get_as_f64!(self, fmi3GetInt16, i16, vrs, out),
            Type::UInt16 => get_as_f64!(self, fmi3GetUInt16, u16, vrs, out),
            Type::Int32 => get_as_f64!(self, fmi3GetInt32, i32, vrs, out),
            Type::UInt32 => get_as_f64!(self, fmi3GetUInt32, u32, vrs, out),
            Type::Int64 | Type::Enumeration => get_as_f64!(self, fmi3GetInt64, i64, vrs, out),
            Type::UInt64 => get_as_f64!(self, fmi3GetUInt64, u64, vrs, out),
            Type::Boolean => with_buf::<bool, _>(out.len(), |buf| {
                let (p, n, v, m) = (vrs.as_ptr(), vrs.len(), buf.as_mut_ptr(), buf.len());
                let s = call_v3!(self, c => fmi3GetBoolean(c, p, n, v, m))?;
                for (o, &x) in out.iter_mut().zip(buf.iter()) {
                    *o = (x as i32).into();
                }
                Ok(s)
            }),
            Type::String | Type::Binary | Type::Clock => Err(self.not_numeric(ty, vrs)),
        }
    }

    /// Set 3.0 variables `vrs`, all of type `ty`, from f64 values (as [`Slave::get3`]).
    pub(super) fn set3(&self, ty: Type, vrs: &[u32], values: &[f64]) -> Result<Status, Error> {
        match ty {
            Type::Float64 => {
                let (p, n, v, m) = (vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len());
                call_v3!(self, c => fmi3SetFloat64(c, p, n, v, m))
            }
            Type::Float32 => set_from_f64!(
                self,
                fmi3SetFloat32,
                f32,
                |x| (x.is_nan() || (x as f32).is_finite() == x.is_finite()).then_some(x as f32),
                vrs,
                values
            ),
            Type::Int8 => set_from_f64!(self, fmi3SetInt8, i8, integer, vrs, values),
            Type::UInt8 => set_from_f64!(self, fmi3SetUInt8, u8, integer, vrs, values),
            Type::Int16 => set_from_f64!(self, fmi3SetInt16, i16, integer, vrs, values),
            Type::UInt16 => set_from_f64!(self, fmi3SetUInt16, u16, integer, vrs, values),
            Type::Int32 => set_from_f64!(self, fmi3SetInt32, i32, integer, vrs, values),
            Type::UInt32 => set_from_f64!(self, fmi3SetUInt32, u32, integer, vrs, values),
            Type::Int64 | Type::Enumeration => {
                set_from_f64!(self, fmi3SetInt64, i64, integer, vrs, values)
            }
            Type::UInt64 => set_from_f64!(self, fmi3SetUInt64, u64, integer, vrs, values),
            Type::Boolean => set_from_f64!(
                self,
                fmi3SetBoolean,
                bool,
                |x| (x == 0.0 || x == 1.0).then_some(x == 1.0),
                vrs,
                values
            ),
            Type::String | Type::Binary | Type::Clock => Err(self.not_numeric(ty, vrs)),
        }
    }

    /// The name of the `k`-th value's variable among `vrs` (scalars) or of the one array.
    fn value_name(&self, vrs: &[u32], k: usize) -> String {
        let vr = if vrs.len() == 1 { vrs[0] } else { vrs[k] };
        match self.info.variable_of_vr(vr) {
            Some(v) if v.is_array() => format!("{}[{}]", v.name, k + 1),
            Some(v) => v.name.clone(),
            None => format!("valueReference {vr}"),
        }
    }

    #[cold]
    fn inexact(&self, f: &'static str, vrs: &[u32], k: usize, x: String) -> Error {
        Error::new(
            &self.name,
            f,
            format!(
                "{} = {x}: beyond 2^53, the master would round it (numbers travel as f64)",
                self.value_name(vrs, k)
            ),
        )
    }

    #[cold]
    fn not_a(&self, f: &'static str, t: &str, vrs: &[u32], k: usize, x: f64) -> Error {
        Error::new(
            &self.name,
            f,
            format!(
                "{} = {x}: not a value of its type ({t})",
                self.value_name(vrs, k)
            ),
        )
    }

    #[cold]
    fn not_numeric(&self, ty: Type, vrs: &[u32]) -> Error {
        Error::new(
            &self.name,
            "get",
            format!(
                "{}: a {} variable has no numeric value",
                self.value_name(vrs, 0),
                ty.as_str()
            ),
        )
    }

    #[cold]
    fn unsupported(&self, op: &str, var: &Variable, why: &str) -> Error {
        Error::new(
            &self.name,
            op,
            format!(
                "{}: {} variables {why}",
                var.name,
                var.type_name(self.version())
            ),
        )
    }

    /// Every value of `var` (a scalar or an array; numbers, Boolean as 0/1, Enumeration)
    /// as f64, into `out` (`var.len()` values).
    pub fn get_values(&self, var: &Variable, out: &mut [f64]) -> Result<Status, Error> {
        if out.len() != var.len() {
            return Err(self.lengths("get", var.len(), out.len()));
        }
        if let Api::V3 { .. } = self.api {
            if var.kind == Kind::Clock {
                return Err(self.unsupported("get", var, "are not supported by cosim"));
            }
            return self.get3(var.ty, &[var.vr], out);
        }
        let vr = [var.vr];
        match var.kind {
            Kind::Real => self.get_real(&vr, out),
            Kind::Integer | Kind::Enumeration | Kind::Boolean => {
                let mut x = [0];
                let s = if var.kind == Kind::Boolean {
                    self.get_boolean(&vr, &mut x)?
                } else {
                    self.get_integer(&vr, &mut x)?
                };
                out[0] = if var.kind == Kind::Boolean {
                    (x[0] != 0) as i32 as f64
                } else {
                    x[0].into()
                };
                Ok(s)
            }
            _ => Err(self.not_numeric(var.ty, &vr)),
        }
    }

    /// Every value of a String or Binary `var` (Binary as lowercase hex, as in a
    /// description's `start`).
    pub fn get_texts(&self, var: &Variable) -> Result<Vec<String>, Error> {
        let n = var.len();
        let (p, nv) = (&var.vr as *const u32, 1);
        match (&self.api, var.kind) {
            (Api::V2 { .. }, Kind::String) => {
                require!(self, fmi2GetString);
                let mut v: Vec<*const c_char> = vec![std::ptr::null(); n];
                let pv = v.as_mut_ptr();
                call_v2!(self, c => fmi2GetString(c, p, nv, pv))?;
                Ok(v.iter().map(|&s| c_text(s)).collect())
            }
            (Api::V3 { .. }, Kind::String) => {
                require!(self, fmi2GetString, fmi3GetString);
                let mut v: Vec<*const c_char> = vec![std::ptr::null(); n];
                let pv = v.as_mut_ptr();
                call_v3!(self, c => fmi3GetString(c, p, nv, pv, n))?;
                Ok(v.iter().map(|&s| c_text(s)).collect())
            }
            (Api::V3 { .. }, Kind::Binary) => Ok(self
                .get_binaries(var)?
                .iter()
                .map(|b| b.iter().map(|x| format!("{x:02x}")).collect())
                .collect()),
            _ => Err(self.unsupported("get", var, "have no text value")),
        }
    }

    /// Every value of a Binary `var` (`fmi3GetBinary`), copied.
    pub fn get_binaries(&self, var: &Variable) -> Result<Vec<Vec<u8>>, Error> {
        require!(self, fmi2GetString, fmi3GetBinary);
        let n = var.len();
        let p = &var.vr as *const u32;
        let mut sizes = vec![0usize; n];
        let mut v: Vec<*const u8> = vec![std::ptr::null(); n];
        let (ps, pv) = (sizes.as_mut_ptr(), v.as_mut_ptr());
        call_v3!(self, c => fmi3GetBinary(c, p, 1, ps, pv, n))?;
        Ok(v.iter()
            .zip(&sizes)
            .map(|(&b, &len)| {
                if b.is_null() {
                    return Vec::new();
                }
                // SAFETY: the FMU returned `len` valid bytes at `b`, valid until its next
                // call.
                unsafe { std::slice::from_raw_parts(b, len) }.to_vec()
            })
            .collect())
    }

    /// The value of a scalar String (its UTF-8 bytes) or Binary `var`, for links.
    pub fn get_bytes(&self, var: &Variable) -> Result<Vec<u8>, Error> {
        let mut v = if var.kind == Kind::Binary {
            self.get_binaries(var)?
        } else {
            self.get_texts(var)?
                .into_iter()
                .map(String::into_bytes)
                .collect()
        };
        Ok(v.pop().unwrap_or_default())
    }

    /// Set a scalar String (from UTF-8 bytes) or Binary `var`, for links.
    pub fn set_bytes(&mut self, var: &Variable, bytes: &[u8]) -> Result<Status, Error> {
        if var.kind == Kind::Binary {
            self.set_binary(var, bytes)
        } else {
            self.set_string(var, &String::from_utf8_lossy(bytes))
        }
    }

    pub fn variable(&self, name: &str) -> Result<&Variable, Error> {
        self.info
            .variable(name)
            .ok_or_else(|| Error::new(&self.name, "set", format!("no variable named \"{name}\"")))
    }

    /// Set variable `name` from text, with the set function of its type: numbers as
    /// decimals (an integer type takes only integers in its range); Enumeration as an item
    /// name or its number; Boolean as `true`/`false`/`1`/`0`; String as it is; Binary as
    /// hex digits. An array takes one value per element, separated by spaces or commas
    /// (brackets optional): `--set gains="1 2 3"`.
    pub fn set_by_name(&mut self, name: &str, text: &str) -> Result<Status, Error> {
        let var = self.variable(name)?.clone();
        let bad =
            |what: &str| Error::new(&self.name, "set", format!("{name} = \"{text}\": {what}"));
        let t = text.trim();
        let items: Vec<&str> = if var.is_array() {
            t.trim_start_matches('[')
                .trim_end_matches(']')
                .split([' ', ',', '\t', '\n'])
                .filter(|s| !s.is_empty())
                .collect()
        } else {
            vec![t]
        };
        if items.len() != var.len() {
            return Err(bad(&format!(
                "{} values for {} elements",
                items.len(),
                var.len()
            )));
        }
        match var.kind {
            Kind::String => return self.set_string(&var, text),
            Kind::Binary => {
                let bytes = hex(t).ok_or_else(|| bad("not hex digits (two per byte)"))?;
                return self.set_binary(&var, &bytes);
            }
            Kind::Clock => return Err(self.unsupported("set", &var, "are not supported by cosim")),
            _ => {}
        }
        let values = items
            .iter()
            .map(|s| self.number_of(&var, s).map_err(|m| bad(&m)))
            .collect::<Result<Vec<f64>, _>>()?;
        match (&self.api, var.kind) {
            (Api::V3 { .. }, _) => self.set3(var.ty, &[var.vr], &values),
            (_, Kind::Real) => self.set_real(&[var.vr], &values),
            (_, Kind::Boolean) => self.set_boolean(&[var.vr], &[values[0] == 1.0]),
            _ => self.set_integer(&[var.vr], &[values[0] as i32]),
        }
    }

    /// One value of `var` from text, as f64 (checked for its type by the set functions).
    fn number_of(&self, var: &Variable, t: &str) -> Result<f64, String> {
        match var.kind {
            Kind::Real => {
                let x: f64 = t.parse().map_err(|_| "not a number")?;
                if !x.is_finite() {
                    return Err("not finite".into());
                }
                Ok(x)
            }
            Kind::Integer => {
                let x: i128 = t.parse().map_err(|_| "not an integer")?;
                let y = x as f64;
                if y as i128 != x {
                    return Err("beyond 2^53: the master carries numbers as f64".into());
                }
                if var.ty == Type::Int32 && i32::try_from(x).is_err() {
                    return Err("not an Integer (32 bits)".into());
                }
                Ok(y)
            }
            Kind::Enumeration => {
                let items = var
                    .declared_type
                    .as_ref()
                    .and_then(|d| self.info.enumerations.get(d));
                match t.parse::<i32>() {
                    Ok(x) => Ok(x.into()),
                    Err(_) => items
                        .and_then(|items| items.iter().find(|(n, _)| n == t).map(|(_, v)| *v))
                        .map(f64::from)
                        .ok_or_else(|| {
                            let names: Vec<&str> = items
                                .into_iter()
                                .flatten()
                                .map(|(n, _)| n.as_str())
                                .collect();
                            format!("not an item of the enumeration ({})", names.join(", "))
                        }),
                }
            }
            Kind::Boolean => match t {
                "true" | "1" => Ok(1.0),
                "false" | "0" => Ok(0.0),
                _ => Err("expected true, false, 1 or 0".into()),
            },
            Kind::String | Kind::Binary | Kind::Clock => Err("not a number".into()),
        }
    }

    /// `fmi2SetString` / `fmi3SetString` of a scalar.
    pub fn set_string(&mut self, var: &Variable, text: &str) -> Result<Status, Error> {
        if var.is_array() {
            return Err(self.unsupported("set", var, "(arrays) are not supported by cosim"));
        }
        require!(self, fmi2SetString, fmi3SetString);
        let s = CString::new(text).map_err(|_| {
            Error::new(
                &self.name,
                "set",
                format!("{}: text contains NUL", var.name),
            )
        })?;
        let ptr = s.as_ptr();
        let (p, v) = (&var.vr as *const u32, &ptr as *const *const c_char);
        call!(self, c => fmi2SetString(c, p, 1, v), fmi3SetString(c, p, 1, v, 1))
    }

    /// `fmi3SetBinary` of a scalar.
    pub fn set_binary(&mut self, var: &Variable, bytes: &[u8]) -> Result<Status, Error> {
        if var.is_array() {
            return Err(self.unsupported("set", var, "(arrays) are not supported by cosim"));
        }
        require!(self, fmi2SetString, fmi3SetBinary);
        let (len, b) = (bytes.len(), bytes.as_ptr());
        let (p, size, v) = (
            &var.vr as *const u32,
            &len as *const usize,
            &b as *const *const u8,
        );
        call_v3!(self, c => fmi3SetBinary(c, p, 1, size, v, 1))
    }

    /// The value of scalar variable `name`, as f64 (integers exactly up to 2^53, Boolean as
    /// 0/1).
    pub fn get_by_name(&self, name: &str) -> Result<f64, Error> {
        let var = self.variable(name)?;
        if var.is_array() {
            return Err(self.unsupported("get", var, "(arrays) have no single value"));
        }
        let mut x = [0.0];
        self.get_values(var, &mut x)?;
        Ok(x[0])
    }
}

/// The text of a C string from the FMU (empty for NULL).
fn c_text(s: *const c_char) -> String {
    if s.is_null() {
        return String::new();
    }
    // SAFETY: the FMU returned a NUL-terminated string, valid until its next call.
    unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned()
}

/// Bytes from hex digits (two per byte, case-insensitive).
fn hex(t: &str) -> Option<Vec<u8>> {
    let t = t.trim();
    if t.len() % 2 != 0 {
        return None;
    }
    (0..t.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(t.get(i..i + 2)?, 16).ok())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers_convert_only_when_integral_and_in_range() {
        assert_eq!(integer::<u8>(255.0), Some(255));
        assert_eq!(integer::<u8>(256.0), None);
        assert_eq!(integer::<u8>(-1.0), None);
        assert_eq!(integer::<i8>(-128.0), Some(-128));
        assert_eq!(integer::<i32>(1.5), None);
        assert_eq!(integer::<i64>(f64::NAN), None);
        assert_eq!(integer::<u64>(2f64.powi(53)), Some(1 << 53));
        assert_eq!(integer::<i64>(2f64.powi(63)), None);
    }

    #[test]
    fn hex_takes_two_digits_per_byte() {
        assert_eq!(hex("0a0B ff"), None);
        assert_eq!(hex("0a0Bff"), Some(vec![10, 11, 255]));
        assert_eq!(hex(""), Some(vec![]));
        assert_eq!(hex("abc"), None);
        assert_eq!(hex("0g"), None);
    }
}
