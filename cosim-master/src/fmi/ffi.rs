//! The only module of the master with `unsafe` code: the FMU's shared
//! library, its C function table, the callbacks handed to it, and raw
//! instance calls.
//!
//! Everything here is `pub(crate)` and returns plain statuses; the safe,
//! error-reporting API is [`crate::fmi::fmu`].
//!
//! Lifetimes: a [`RawLibrary`] owns the `libloading::Library` (inside fmi-sys's
//! `Fmi2Binding`) together with the function pointers copied out of it, so a
//! pointer can never outlive its library. Each [`RawInstance`] holds an `Arc`
//! to its library, so the library is unloaded only after the last instance
//! was freed.

use std::ffi::{CStr, CString, c_char, c_void};
use std::path::Path;
use std::ptr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use fmi_sys::fmi2 as sys;

/// An fmi2Status as returned by the FMU.
pub(crate) type RawStatus = sys::fmi2Status;

/// One message an FMU sent to the logger callback.
#[derive(Debug, Clone)]
pub(crate) struct LogMessage {
    /// The fmi2Status the FMU gave the message.
    pub status: RawStatus,
    /// The category (may be empty).
    pub category: String,
    /// The message, formatted.
    pub message: String,
}

/// How many messages an instance keeps between two drains; older ones are dropped.
const MAX_BUFFERED_MESSAGES: usize = 1000;

/// The componentEnvironment of one instance: where its log messages go.
#[derive(Debug, Default)]
pub(crate) struct LogBuffer {
    messages: Mutex<Vec<LogMessage>>,
    /// Set by every push, cleared by a drain: most FMI calls log nothing, and then a drain
    /// is one atomic swap instead of a lock (it runs after every call).
    pending: AtomicBool,
}

impl LogBuffer {
    /// Takes every message received since the last drain.
    pub fn drain(&self) -> Vec<LogMessage> {
        // A push sets `pending` after its message is in (under the lock), so a message is
        // never missed: one pushed after the swap is taken now or by the next drain.
        if !self.pending.swap(false, Ordering::AcqRel) {
            return Vec::new();
        }
        match self.messages.lock() {
            Ok(mut m) => std::mem::take(&mut *m),
            Err(poisoned) => std::mem::take(&mut *poisoned.into_inner()),
        }
    }

    /// Whether a message arrived since the last drain (one load: the check after every
    /// call of the stepping loop, where messages are rare).
    #[inline]
    pub fn is_pending(&self) -> bool {
        self.pending.load(Ordering::Acquire)
    }

    fn push(&self, msg: LogMessage) {
        let mut m = match self.messages.lock() {
            Ok(m) => m,
            Err(poisoned) => poisoned.into_inner(),
        };
        if m.len() >= MAX_BUFFERED_MESSAGES {
            m.remove(0);
        }
        m.push(msg);
        self.pending.store(true, Ordering::Release);
    }
}

unsafe extern "C" {
    /// The variadic logger compiled from `c/logger.c`; it formats the message
    /// with vsnprintf and calls [`cosim_master_log_sink`].
    fn cosim_master_fmi2_logger(
        env: sys::fmi2ComponentEnvironment,
        instance_name: sys::fmi2String,
        status: sys::fmi2Status,
        category: sys::fmi2String,
        message: sys::fmi2String,
        ...
    );
}

/// Receives each formatted log message from the C shim.
///
/// Never unwinds into C: every step that could panic runs inside `catch_unwind`.
#[unsafe(no_mangle)]
extern "C" fn cosim_master_log_sink(
    env: sys::fmi2ComponentEnvironment,
    instance_name: sys::fmi2String,
    status: sys::fmi2Status,
    category: sys::fmi2String,
    message: sys::fmi2String,
) {
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: the C shim passes either NULL or NUL-terminated strings that
        // live for the duration of this call.
        let text = |p: *const c_char| {
            if p.is_null() {
                String::new()
            } else {
                unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
            }
        };
        let msg = LogMessage {
            status,
            category: text(category),
            message: text(message),
        };
        if env.is_null() {
            // An FMU that loses its componentEnvironment still gets heard.
            eprintln!("[{}] {}", text(instance_name), msg.message);
            return;
        }
        // SAFETY: the only componentEnvironment we hand out is a pointer to the
        // `LogBuffer` boxed inside a `RawInstance`, which outlives the FMU
        // instance (it is dropped only after fmi2FreeInstance returned).
        let buffer = unsafe { &*(env as *const LogBuffer) };
        buffer.push(msg);
    });
}

/// The FMI 2.0 functions the master calls, copied out of the binding.
#[derive(Clone, Copy)]
struct Functions {
    get_version: unsafe extern "C" fn() -> *const c_char,
    get_types_platform: unsafe extern "C" fn() -> *const c_char,
    instantiate: unsafe extern "C" fn(
        sys::fmi2String,
        sys::fmi2Type,
        sys::fmi2String,
        sys::fmi2String,
        *const sys::fmi2CallbackFunctions,
        sys::fmi2Boolean,
        sys::fmi2Boolean,
    ) -> sys::fmi2Component,
    free_instance: unsafe extern "C" fn(sys::fmi2Component),
    setup_experiment: unsafe extern "C" fn(
        sys::fmi2Component,
        sys::fmi2Boolean,
        sys::fmi2Real,
        sys::fmi2Real,
        sys::fmi2Boolean,
        sys::fmi2Real,
    ) -> RawStatus,
    enter_initialization_mode: unsafe extern "C" fn(sys::fmi2Component) -> RawStatus,
    exit_initialization_mode: unsafe extern "C" fn(sys::fmi2Component) -> RawStatus,
    terminate: unsafe extern "C" fn(sys::fmi2Component) -> RawStatus,
    get_real: unsafe extern "C" fn(
        sys::fmi2Component,
        *const sys::fmi2ValueReference,
        usize,
        *mut sys::fmi2Real,
    ) -> RawStatus,
    get_integer: unsafe extern "C" fn(
        sys::fmi2Component,
        *const sys::fmi2ValueReference,
        usize,
        *mut sys::fmi2Integer,
    ) -> RawStatus,
    get_boolean: unsafe extern "C" fn(
        sys::fmi2Component,
        *const sys::fmi2ValueReference,
        usize,
        *mut sys::fmi2Boolean,
    ) -> RawStatus,
    get_string: unsafe extern "C" fn(
        sys::fmi2Component,
        *const sys::fmi2ValueReference,
        usize,
        *mut sys::fmi2String,
    ) -> RawStatus,
    set_real: unsafe extern "C" fn(
        sys::fmi2Component,
        *const sys::fmi2ValueReference,
        usize,
        *const sys::fmi2Real,
    ) -> RawStatus,
    set_integer: unsafe extern "C" fn(
        sys::fmi2Component,
        *const sys::fmi2ValueReference,
        usize,
        *const sys::fmi2Integer,
    ) -> RawStatus,
    set_boolean: unsafe extern "C" fn(
        sys::fmi2Component,
        *const sys::fmi2ValueReference,
        usize,
        *const sys::fmi2Boolean,
    ) -> RawStatus,
    set_string: unsafe extern "C" fn(
        sys::fmi2Component,
        *const sys::fmi2ValueReference,
        usize,
        *const sys::fmi2String,
    ) -> RawStatus,
    do_step: unsafe extern "C" fn(
        sys::fmi2Component,
        sys::fmi2Real,
        sys::fmi2Real,
        sys::fmi2Boolean,
    ) -> RawStatus,
}

/// A loaded FMU shared library and its function table.
pub(crate) struct RawLibrary {
    functions: Functions,
    // Declared after `functions` only for readability: the pointers are Copy
    // and have no destructor; what matters is that they are private and live
    // exactly as long as this struct, which owns the library.
    _binding: sys::Fmi2Binding,
}

impl RawLibrary {
    /// Loads the shared library at `path` and resolves the functions the master calls.
    ///
    /// The error is a message naming the missing symbol or the loader's reason.
    pub fn load(path: &Path) -> Result<Self, String> {
        // SAFETY: loading a library runs its initializers; an FMU is trusted
        // code by construction (the user asked us to run it).
        let binding = unsafe { sys::Fmi2Binding::new(path) }
            .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        macro_rules! take {
            ($field:ident) => {
                match &binding.$field {
                    Ok(f) => *f,
                    Err(_) => {
                        return Err(format!(
                            "{} does not export {}, which every FMI 2.0 Co-Simulation FMU must",
                            path.display(),
                            stringify!($field)
                        ))
                    }
                }
            };
        }
        let functions = Functions {
            get_version: take!(fmi2GetVersion),
            get_types_platform: take!(fmi2GetTypesPlatform),
            instantiate: take!(fmi2Instantiate),
            free_instance: take!(fmi2FreeInstance),
            setup_experiment: take!(fmi2SetupExperiment),
            enter_initialization_mode: take!(fmi2EnterInitializationMode),
            exit_initialization_mode: take!(fmi2ExitInitializationMode),
            terminate: take!(fmi2Terminate),
            get_real: take!(fmi2GetReal),
            get_integer: take!(fmi2GetInteger),
            get_boolean: take!(fmi2GetBoolean),
            get_string: take!(fmi2GetString),
            set_real: take!(fmi2SetReal),
            set_integer: take!(fmi2SetInteger),
            set_boolean: take!(fmi2SetBoolean),
            set_string: take!(fmi2SetString),
            do_step: take!(fmi2DoStep),
        };
        Ok(RawLibrary {
            functions,
            _binding: binding,
        })
    }

    /// `fmi2GetVersion()` and `fmi2GetTypesPlatform()`, as strings.
    pub fn version_and_platform(&self) -> (String, String) {
        let read = |f: unsafe extern "C" fn() -> *const c_char| {
            // SAFETY: both functions take no arguments and return a static
            // NUL-terminated string (or, if the FMU is broken, NULL, handled).
            let p = unsafe { f() };
            if p.is_null() {
                String::from("(null)")
            } else {
                unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
            }
        };
        (
            read(self.functions.get_version),
            read(self.functions.get_types_platform),
        )
    }
}

/// One instantiated FMU (an fmi2Component) with the callbacks it was given.
pub(crate) struct RawInstance {
    component: sys::fmi2Component,
    library: Arc<RawLibrary>,
    // Kept alive (and at a fixed address) for as long as the component: the
    // FMU may keep pointers to both.
    _callbacks: Box<sys::fmi2CallbackFunctions>,
    log: Box<LogBuffer>,
}

// SAFETY: an FMI 2.0 component may be used from any thread as long as calls
// to one component are not concurrent; `RawInstance` methods take `&mut self`
// for every FMU call, which guarantees that. The log buffer is a Mutex.
unsafe impl Send for RawInstance {}

impl RawInstance {
    /// Calls fmi2Instantiate for a Co-Simulation instance.
    ///
    /// Returns the instance, or the messages the FMU logged when it returned NULL.
    pub fn instantiate(
        library: Arc<RawLibrary>,
        instance_name: &str,
        guid: &str,
        resource_uri: &str,
        logging_on: bool,
    ) -> Result<Self, Vec<LogMessage>> {
        let cstr = |s: &str| {
            CString::new(s).map_err(|_| {
                vec![LogMessage {
                    status: sys::fmi2Status_fmi2Error,
                    category: String::new(),
                    message: format!("\"{s}\" contains a NUL character"),
                }]
            })
        };
        let name = cstr(instance_name)?;
        let guid = cstr(guid)?;
        let resources = cstr(resource_uri)?;
        let log = Box::<LogBuffer>::default();
        let callbacks = Box::new(sys::fmi2CallbackFunctions {
            logger: Some(cosim_master_fmi2_logger),
            allocateMemory: Some(libc::calloc),
            freeMemory: Some(libc::free),
            stepFinished: None,
            componentEnvironment: &*log as *const LogBuffer as *mut c_void,
        });
        // SAFETY: all strings are NUL-terminated and outlive the call (FMI 2.0
        // says the FMU copies them); `callbacks` and the buffer it points to
        // are boxed and kept in the returned RawInstance for its whole life.
        let component = unsafe {
            (library.functions.instantiate)(
                name.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks,
                0,
                i32::from(logging_on),
            )
        };
        if component.is_null() {
            return Err(log.drain());
        }
        Ok(RawInstance {
            component,
            library,
            _callbacks: callbacks,
            log,
        })
    }

    /// The messages logged since the last call to this method.
    pub fn drain_log(&self) -> Vec<LogMessage> {
        self.log.drain()
    }

    /// Whether messages are waiting for [`Self::drain_log`].
    #[inline]
    pub fn log_pending(&self) -> bool {
        self.log.is_pending()
    }

    fn f(&self) -> &Functions {
        &self.library.functions
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> RawStatus {
        // SAFETY: `component` is a live instance of this library (freed only in Drop).
        unsafe {
            (self.f().setup_experiment)(
                self.component,
                i32::from(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                i32::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> RawStatus {
        // SAFETY: live component.
        unsafe { (self.f().enter_initialization_mode)(self.component) }
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization_mode(&mut self) -> RawStatus {
        // SAFETY: live component.
        unsafe { (self.f().exit_initialization_mode)(self.component) }
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> RawStatus {
        // SAFETY: live component.
        unsafe { (self.f().terminate)(self.component) }
    }

    /// fmi2DoStep with noSetFMUStatePriorToCurrentPoint = fmi2True.
    pub fn do_step(&mut self, t: f64, h: f64) -> RawStatus {
        // SAFETY: live component.
        unsafe { (self.f().do_step)(self.component, t, h, 1) }
    }

    /// fmi2GetReal; `out` has one slot per value reference.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> RawStatus {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: both slices have `vrs.len()` elements, as the call requires.
        unsafe { (self.f().get_real)(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }

    /// fmi2GetInteger.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> RawStatus {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: both slices have `vrs.len()` elements.
        unsafe { (self.f().get_integer)(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }

    /// fmi2GetBoolean.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> RawStatus {
        assert_eq!(vrs.len(), out.len());
        let mut raw = vec![0 as sys::fmi2Boolean; vrs.len()];
        // SAFETY: `raw` has `vrs.len()` elements.
        let status = unsafe {
            (self.f().get_boolean)(self.component, vrs.as_ptr(), vrs.len(), raw.as_mut_ptr())
        };
        for (o, r) in out.iter_mut().zip(raw) {
            *o = r != 0;
        }
        status
    }

    /// fmi2GetString; the strings are copied before returning.
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> RawStatus {
        assert_eq!(vrs.len(), out.len());
        let mut raw: Vec<sys::fmi2String> = vec![ptr::null(); vrs.len()];
        // SAFETY: `raw` has `vrs.len()` elements; the FMU fills them with
        // pointers valid until its next call, and we copy them right away.
        let status = unsafe {
            (self.f().get_string)(self.component, vrs.as_ptr(), vrs.len(), raw.as_mut_ptr())
        };
        for (o, p) in out.iter_mut().zip(raw) {
            *o = if p.is_null() {
                String::new()
            } else {
                // SAFETY: non-null pointer to a NUL-terminated string, see above.
                unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
            };
        }
        status
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> RawStatus {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: both slices have `vrs.len()` elements.
        unsafe { (self.f().set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// fmi2SetInteger.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> RawStatus {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: both slices have `vrs.len()` elements.
        unsafe { (self.f().set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> RawStatus {
        assert_eq!(vrs.len(), values.len());
        let raw: Vec<sys::fmi2Boolean> = values.iter().map(|&b| i32::from(b)).collect();
        // SAFETY: `raw` has `vrs.len()` elements.
        unsafe { (self.f().set_boolean)(self.component, vrs.as_ptr(), vrs.len(), raw.as_ptr()) }
    }

    /// fmi2SetString. Each value must be free of NUL characters (checked by the caller).
    pub fn set_string(&mut self, vrs: &[u32], values: &[CString]) -> RawStatus {
        assert_eq!(vrs.len(), values.len());
        let ptrs: Vec<sys::fmi2String> = values.iter().map(|s| s.as_ptr()).collect();
        // SAFETY: `ptrs` has `vrs.len()` pointers to NUL-terminated strings
        // that outlive the call; the FMU copies them.
        unsafe { (self.f().set_string)(self.component, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) }
    }
}

impl Drop for RawInstance {
    fn drop(&mut self) {
        // SAFETY: `component` came from fmi2Instantiate of this library and
        // is freed exactly once, here. The callbacks and the log buffer are
        // dropped after this (fields drop after `drop` returns).
        unsafe { (self.f().free_instance)(self.component) }
    }
}

/// fmi2Status names, for messages.
pub(crate) fn status_name(status: RawStatus) -> &'static str {
    match status {
        sys::fmi2Status_fmi2OK => "fmi2OK",
        sys::fmi2Status_fmi2Warning => "fmi2Warning",
        sys::fmi2Status_fmi2Discard => "fmi2Discard",
        sys::fmi2Status_fmi2Error => "fmi2Error",
        sys::fmi2Status_fmi2Fatal => "fmi2Fatal",
        sys::fmi2Status_fmi2Pending => "fmi2Pending",
        _ => "an invalid fmi2Status",
    }
}

/// fmi2OK.
pub(crate) const OK: RawStatus = sys::fmi2Status_fmi2OK;
/// fmi2Warning.
pub(crate) const WARNING: RawStatus = sys::fmi2Status_fmi2Warning;
/// fmi2Discard.
pub(crate) const DISCARD: RawStatus = sys::fmi2Status_fmi2Discard;
