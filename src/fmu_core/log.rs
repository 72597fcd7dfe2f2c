//! Logging of both FMI versions: the environment's callback in the form its version defines,
//! the log categories, and the rewriting of long numbers in messages.

use std::borrow::Cow;
use std::ffi::{CStr, CString, c_void};

use super::{DISCARD, ERROR, OK, WARNING};

/// Names of the log categories every FMU of this project declares, in the order of
/// `modelDescription.xml`; the descriptions are per version (`fmi2::instance_log_categories`,
/// `fmi3::log_categories`), since they name the version's status values.
pub const LOG_CATEGORY_NAMES: [&str; 6] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];

/// The index in [`LOG_CATEGORY_NAMES`] of the category of a message with `status`.
pub(crate) fn category_of(status: i32) -> usize {
    match status {
        OK => 0,
        WARNING => 1,
        DISCARD => 2,
        ERROR => 3,
        _ => 4,
    }
}

/// How a skin calls its version's logging callback `callback` (the environment's function
/// pointer, erased): with `env`, the instance `name`, `status`, `category` and the message
/// `text`, which must reach the user as it is (FMI 2.0's variadic logger gets the format
/// `"%s"`). Each skin supplies its own, so the core names no C type of either version.
pub(crate) type SendFn = unsafe fn(
    callback: *const c_void,
    env: *mut c_void,
    name: &CStr,
    status: i32,
    category: &CStr,
    text: &CStr,
);

/// The environment's logging callback and the skin's way to call it ([`SendFn`]).
#[derive(Clone, Copy)]
pub(crate) struct Logger {
    /// The callback; null when the environment gave none.
    callback: *const c_void,
    send: SendFn,
}

impl Logger {
    /// `callback` (null: no logger) called through `send`.
    pub(crate) fn new(callback: *const c_void, send: SendFn) -> Logger {
        Logger { callback, send }
    }

    /// Send `msg` (its numbers compacted, NULs replaced) with `status` to the callback, if any.
    pub(crate) fn send(self, env: *mut c_void, name: &CString, status: i32, msg: &str) {
        if self.callback.is_null() {
            return;
        }
        let cat = LOG_CATEGORY_NAMES[category_of(status)];
        let category = CString::new(cat).unwrap_or_default();
        let text = CString::new(compact_numbers(msg).replace('\0', " ")).unwrap_or_default();
        // SAFETY: `send` is the skin's caller of this very callback; the strings outlive
        // the call.
        unsafe { (self.send)(self.callback, env, name, status, &category, &text) }
    }
}

/// `msg` with every number that Rust's `{}` wrote in full positional notation rewritten in
/// scientific notation: `{}` of an `f64` never uses an exponent, so 1e300 is a 301-digit
/// integer and 1e-300 a 302-character fraction. Every log line passes through here, so a
/// message anywhere in the models may format its values with plain `{}`. A maximal run of
/// digits (with at most one decimal point) that is not part of a word (hex of a GUID, a
/// name like `x_1`, `1e-3`) and whose value is at least 1e16 or below 1e-5 is replaced by the
/// shortest round-trip `{:e}` form of the same `f64` (Rust's `{}` is shortest round-trip too,
/// so the value is unchanged). Integers of 17 or more digits would be rewritten as well; the
/// layer and the models log none (value references and seeds have at most 10).
pub(crate) fn compact_numbers(msg: &str) -> Cow<'_, str> {
    let b = msg.as_bytes();
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    // Continues the token as a word: a letter, `_`, or a `.` followed by a digit (`1.2.3`).
    let continues = |i: usize| {
        i < b.len()
            && (word(b[i]) || (b[i] == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit)))
    };
    let mut out: Option<String> = None;
    let (mut i, mut copied) = (0, 0);
    while i < b.len() {
        if !b[i].is_ascii_digit() || (i > 0 && (word(b[i - 1]) || b[i - 1] == b'.')) {
            i += 1;
            continue;
        }
        let start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
            i += 1;
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
        }
        if continues(i) {
            // Part of a word or a number in another notation: skip the rest of the word.
            while continues(i) {
                i += 1;
            }
            continue;
        }
        let token = &msg[start..i];
        let Ok(x) = token.parse::<f64>() else {
            continue;
        };
        if x >= 1e16 || (x > 0.0 && x < 1e-5) {
            let o = out.get_or_insert_with(|| String::with_capacity(msg.len()));
            o.push_str(&msg[copied..start]);
            o.push_str(&format!("{x:e}"));
            copied = i;
        }
    }
    match out {
        None => Cow::Borrowed(msg),
        Some(mut o) => {
            o.push_str(&msg[copied..]);
            Cow::Owned(o)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::compact_numbers;

    #[test]
    fn long_numbers_in_log_messages_become_scientific() {
        let huge = format!("h = {} s, t = {}", 1e300, -2.5e16);
        assert_eq!(compact_numbers(&huge), "h = 1e300 s, t = -2.5e16");
        let tiny = format!("x = {} m", 1.25e-300);
        assert_eq!(compact_numbers(&tiny), "x = 1.25e-300 m");
        for kept in [
            "x_1 = 0.001 m at t = 1234.5, vr 4294967295",
            "GUID {8e3a0000-0000-1111-2222-333344445555}",
            "already 1e300, and 12345678901234567890abc",
            "v = 9999999999999998 and 0.00001",
        ] {
            assert_eq!(compact_numbers(kept), kept);
        }
        let value = 1.234_567_890_123_456_7e200;
        let msg = format!("k = {value}.");
        assert_eq!(compact_numbers(&msg), format!("k = {value:e}."));
        assert_eq!(format!("{value:e}").parse::<f64>().unwrap(), value);
    }
}
