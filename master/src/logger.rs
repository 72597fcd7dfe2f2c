//! Capture of FMU log messages, per instance.
//!
//! FMI 2.0 FMUs log through the `fmi2CallbackLogger` we pass at instantiation. That callback is C
//! variadic, which stable Rust cannot implement, so we use the one of the `fmi` crate
//! ([`fmi::fmi2::binding::logger::callback_logger_handler`]): it formats the message with
//! `vsnprintf` and forwards it to the [`log`] crate with `target` = instance name and
//! `module_path` = `"logger"`. The [`log::Log`] installed here keeps the last
//! [`MAX_LINES`] FMU messages of every registered instance, so that an error can be
//! reported together with the failing component's log, and echoes them to stderr when
//! verbose.
//!
//! FMI 3.0's `fmi3LogMessageCallback` is not variadic and receives the `instanceEnvironment`
//! pointer given at instantiation: [`fmi3_log`] takes it as the instance's [`Environment`]
//! and writes to its buffer directly (the same lines, the same echo), no lookup by name.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

/// Messages kept per instance (older ones are dropped).
pub const MAX_LINES: usize = 200;

/// The log of one instance: `"[level] message"` lines, oldest first.
pub type LogBuffer = Arc<Mutex<Vec<String>>>;

struct Capture {
    instances: Mutex<HashMap<String, LogBuffer>>,
    verbose: AtomicBool,
}

static CAPTURE: OnceLock<Capture> = OnceLock::new();

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }

    fn log(&self, record: &log::Record) {
        let from_fmu = record.module_path() == Some("logger");
        let verbose = self.verbose.load(Ordering::Relaxed);
        if from_fmu {
            let buffer = self
                .instances
                .lock()
                .ok()
                .and_then(|m| m.get(record.target()).cloned());
            keep(
                buffer.as_deref(),
                record.target(),
                record.level(),
                record.args(),
            );
        } else if record.level() <= log::Level::Warn
            || (verbose && record.level() <= log::Level::Info)
        {
            eprintln!(
                "[{}] {}: {}",
                record.level(),
                record.target(),
                record.args()
            );
        }
    }

    fn flush(&self) {}
}

/// Store one FMU message as `"[level] message"` in `buffer` (at most [`MAX_LINES`], the
/// oldest dropped) and echo it when verbose.
fn keep(
    buffer: Option<&Mutex<Vec<String>>>,
    instance: &str,
    level: log::Level,
    message: &dyn std::fmt::Display,
) {
    let line = format!("[{level}] {message}");
    if capture().verbose.load(Ordering::Relaxed) {
        eprintln!("{instance}: {line}");
    }
    if let Some(buffer) = buffer
        && let Ok(mut lines) = buffer.lock()
    {
        if lines.len() >= MAX_LINES {
            lines.remove(0);
        }
        lines.push(line);
    }
}

/// The level of an FMU message of status `s`, as the `fmi` crate maps FMI 2.0 statuses
/// (Discard at trace level), so that both versions' logs read alike.
fn level(s: crate::Status) -> log::Level {
    match s {
        crate::Status::Ok => log::Level::Info,
        crate::Status::Warning => log::Level::Warn,
        crate::Status::Discard | crate::Status::Pending => log::Level::Trace,
        crate::Status::Error | crate::Status::Fatal => log::Level::Error,
    }
}

/// What an FMI 3.0 instance gets as its `instanceEnvironment`: its unique name and log.
/// Boxed and owned by the slave, so the pointer stays valid until the instance is freed.
pub struct Environment {
    pub instance: String,
    pub buffer: LogBuffer,
}

/// The `fmi3LogMessageCallback` of every FMI 3.0 instance (see the module documentation).
///
/// # Safety
/// `env` is null or points to a live [`Environment`]; `category` and `message` are null or
/// NUL-terminated strings (the FMI 3.0 contract).
pub unsafe extern "C" fn fmi3_log(
    env: *mut std::ffi::c_void,
    status: u32,
    _category: *const std::ffi::c_char,
    message: *const std::ffi::c_char,
) {
    // A panic must not unwind into the FMU's C frames.
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: per the contract above.
        let env = unsafe { (env as *const Environment).as_ref() };
        let text = if message.is_null() {
            std::borrow::Cow::Borrowed("")
        } else {
            unsafe { std::ffi::CStr::from_ptr(message) }.to_string_lossy()
        };
        keep(
            env.map(|e| &*e.buffer),
            env.map_or("?", |e| e.instance.as_str()),
            level(crate::Status::from_fmi3(status)),
            &text,
        );
    });
}

fn capture() -> &'static Capture {
    CAPTURE.get_or_init(|| Capture {
        instances: Mutex::new(HashMap::new()),
        verbose: AtomicBool::new(false),
    })
}

struct Forward;

impl log::Log for Forward {
    fn enabled(&self, m: &log::Metadata) -> bool {
        capture().enabled(m)
    }
    fn log(&self, r: &log::Record) {
        capture().log(r)
    }
    fn flush(&self) {}
}

/// Install the capturing logger (idempotent). Returns `false` if another logger was already
/// installed by the application, in which case FMU messages go there and errors carry no log.
pub fn install() -> bool {
    static ONCE: OnceLock<bool> = OnceLock::new();
    *ONCE.get_or_init(|| {
        let ok = log::set_logger(&Forward).is_ok();
        if ok {
            log::set_max_level(log::LevelFilter::Trace);
        }
        ok
    })
}

/// Echo FMU messages (and the master's informational messages) to stderr.
pub fn set_verbose(on: bool) {
    capture().verbose.store(on, Ordering::Relaxed);
}

/// Start capturing the messages of an instance called `name`. Returns the instance name to
/// pass to `fmi2Instantiate`, unique among the live instances (`name`, or `name#2`, `name#3`,
/// ... while an instance of that name lives, e.g. in the parallel runs of a study: FMU
/// messages are routed by instance name), and the buffer that fills as it logs.
pub fn register(name: &str) -> (String, LogBuffer) {
    install();
    let buffer = LogBuffer::default();
    let mut unique = name.to_owned();
    if let Ok(mut m) = capture().instances.lock() {
        let mut k = 1;
        while m.contains_key(&unique) {
            k += 1;
            unique = format!("{name}#{k}");
        }
        m.insert(unique.clone(), buffer.clone());
    }
    (unique, buffer)
}

/// Stop capturing for `name` (only if `buffer` is still the one registered for it).
pub fn unregister(name: &str, buffer: &LogBuffer) {
    if let Ok(mut m) = capture().instances.lock()
        && m.get(name).is_some_and(|b| Arc::ptr_eq(b, buffer))
    {
        m.remove(name);
    }
}
