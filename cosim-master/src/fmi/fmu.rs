//! The safe API over an FMU: [`Fmu`] (an unpacked archive, its model
//! description and its loaded library) and [`Instance`] (one fmi2Component),
//! whose calls turn fmi2Status into [`Result`].
//!
//! Status handling: fmi2OK passes; fmi2Warning passes and its log lines are
//! printed to stderr; fmi2Discard, fmi2Error, fmi2Fatal and fmi2Pending become
//! [`Error::Fmi`] naming the instance, the call and every message the FMU
//! logged during that call.

use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::ffi::{self, LogMessage, RawInstance, RawLibrary};
use super::model_description::{ModelDescription, ScalarVariable};
use crate::error::{Error, Result};
use crate::value::{Value, VarType};

/// Which FMU log messages are echoed to stderr (errors always reach the user
/// through the returned [`Error`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LogLevel {
    /// Echo nothing.
    Quiet,
    /// Echo messages the FMU logged with status fmi2Warning or worse (default).
    #[default]
    Warnings,
    /// Echo every message, also those logged with fmi2OK.
    All,
}

/// The platform folder of `binaries/` for this build (FMI 2.0 §2.3).
pub const PLATFORM: &str = if cfg!(target_os = "windows") {
    "win64"
} else if cfg!(target_os = "macos") {
    "darwin64"
} else {
    "linux64"
};

const LIBRARY_EXTENSION: &str = if cfg!(target_os = "windows") {
    "dll"
} else if cfg!(target_os = "macos") {
    "dylib"
} else {
    "so"
};

struct FmuInner {
    // Field order matters: the library is unloaded before the folder it was
    // loaded from is removed.
    library: Arc<RawLibrary>,
    description: ModelDescription,
    source: PathBuf,
    root: PathBuf,
    _unpacked: Option<tempfile::TempDir>,
}

/// A loaded FMI 2.0 Co-Simulation FMU. Cheap to clone (shared).
///
/// A `.fmu` archive is unpacked into a temporary folder that is removed when
/// the last clone of the `Fmu` and the last of its [`Instance`]s are dropped.
#[derive(Clone)]
pub struct Fmu {
    inner: Arc<FmuInner>,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("source", &self.inner.source)
            .field("model", &self.inner.description.model_name)
            .finish()
    }
}

impl Fmu {
    /// Loads a `.fmu` archive, or an already unpacked FMU folder.
    pub fn load(path: impl AsRef<Path>) -> Result<Self> {
        let source = path.as_ref().to_path_buf();
        let (root, unpacked) = if source.is_dir() {
            (source.clone(), None)
        } else {
            let dir = unpack(&source)?;
            (dir.path().to_path_buf(), Some(dir))
        };
        let description = read_model_description(&source, &root)?;
        let id = &description.co_simulation.model_identifier;
        let lib_path = root
            .join("binaries")
            .join(PLATFORM)
            .join(format!("{id}.{LIBRARY_EXTENSION}"));
        if !lib_path.is_file() {
            return Err(Error::Load {
                fmu: id.clone(),
                message: format!(
                    "{} has no binaries/{PLATFORM}/{id}.{LIBRARY_EXTENSION}: the FMU was not built for this platform",
                    source.display()
                ),
            });
        }
        let library = RawLibrary::load(&lib_path).map_err(|message| Error::Load {
            fmu: id.clone(),
            message,
        })?;
        Ok(Fmu {
            inner: Arc::new(FmuInner {
                library: Arc::new(library),
                description,
                source,
                root,
                _unpacked: unpacked,
            }),
        })
    }

    /// The parsed modelDescription.xml.
    pub fn description(&self) -> &ModelDescription {
        &self.inner.description
    }

    /// The path the FMU was loaded from.
    pub fn source(&self) -> &Path {
        &self.inner.source
    }

    /// The `resources` folder as a `file:` URI with a trailing slash.
    pub fn resource_uri(&self) -> Result<String> {
        let dir = self.inner.root.join("resources");
        let absolute = std::path::absolute(&dir).map_err(|e| Error::io(&dir, e))?;
        url::Url::from_directory_path(&absolute)
            .map(|u| u.to_string())
            .map_err(|()| {
                Error::Config(format!(
                    "cannot express {} as a file URI",
                    absolute.display()
                ))
            })
    }

    /// `fmi2GetVersion()` and `fmi2GetTypesPlatform()` as reported by the binary.
    pub fn version_and_platform(&self) -> (String, String) {
        self.inner.library.version_and_platform()
    }

    /// Creates a Co-Simulation instance named `name`, passing the GUID of the
    /// model description (so a binary built for another interface refuses).
    pub fn instantiate(&self, name: &str, log_level: LogLevel) -> Result<Instance> {
        let uri = self.resource_uri()?;
        let md = &self.inner.description;
        let raw = RawInstance::instantiate(
            self.inner.library.clone(),
            name,
            &md.guid,
            &uri,
            true,
        )
        .map_err(|log| {
            echo(name, &log, log_level);
            Error::Fmi {
                instance: name.to_string(),
                fmu: md.co_simulation.model_identifier.clone(),
                call: "fmi2Instantiate".to_string(),
                status: "NULL (the FMU refused to instantiate; a GUID mismatch between modelDescription.xml and the binary is a common cause)".to_string(),
                log: log.iter().map(format_message).collect(),
            }
        })?;
        let instance = Instance {
            raw,
            fmu: self.clone(),
            name: name.to_string(),
            log_level,
        };
        echo(name, &instance.raw.drain_log(), log_level);
        Ok(instance)
    }
}

fn unpack(archive: &Path) -> Result<tempfile::TempDir> {
    let file = std::fs::File::open(archive).map_err(|e| Error::io(archive, e))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|source| Error::Zip {
        path: archive.to_path_buf(),
        source,
    })?;
    let dir = tempfile::Builder::new()
        .prefix("cosim-fmu-")
        .tempdir()
        .map_err(|e| Error::io(std::env::temp_dir(), e))?;
    zip.extract(dir.path()).map_err(|source| Error::Zip {
        path: archive.to_path_buf(),
        source,
    })?;
    Ok(dir)
}

fn read_model_description(source: &Path, root: &Path) -> Result<ModelDescription> {
    let xml_path = root.join("modelDescription.xml");
    let text = std::fs::read_to_string(&xml_path).map_err(|e| Error::ModelDescription {
        path: source.to_path_buf(),
        message: format!("cannot read modelDescription.xml: {e}"),
    })?;
    ModelDescription::parse(&text).map_err(|message| Error::ModelDescription {
        path: source.to_path_buf(),
        message: format!("modelDescription.xml: {message}"),
    })
}

fn format_message(m: &LogMessage) -> String {
    if m.category.is_empty() {
        format!("[{}] {}", ffi::status_name(m.status), m.message)
    } else {
        format!(
            "[{}] {}: {}",
            ffi::status_name(m.status),
            m.category,
            m.message
        )
    }
}

fn echo(instance: &str, messages: &[LogMessage], level: LogLevel) {
    for m in messages {
        let show = match level {
            LogLevel::Quiet => false,
            LogLevel::Warnings => m.status != ffi::OK,
            LogLevel::All => true,
        };
        if show {
            eprintln!("{instance}: {}", format_message(m));
        }
    }
}

/// One running instance of an [`Fmu`] (an fmi2Component).
///
/// Dropping it calls fmi2FreeInstance; call [`Instance::terminate`] first for
/// an orderly end.
pub struct Instance {
    raw: RawInstance,
    fmu: Fmu,
    name: String,
    log_level: LogLevel,
}

impl Instance {
    /// The instance name given at instantiation.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The FMU this is an instance of.
    pub fn fmu(&self) -> &Fmu {
        &self.fmu
    }

    #[inline]
    fn check(&self, call: &str, status: ffi::RawStatus) -> Result<()> {
        // The common case of the stepping loop: fmi2OK and nothing logged.
        if status == ffi::OK && !self.raw.log_pending() {
            return Ok(());
        }
        self.check_messages(call, status)
    }

    /// [`Self::check`] when the FMU logged something or did not return fmi2OK.
    #[cold]
    fn check_messages(&self, call: &str, status: ffi::RawStatus) -> Result<()> {
        let log = self.raw.drain_log();
        if status == ffi::OK || status == ffi::WARNING {
            if status == ffi::WARNING && log.is_empty() && self.log_level != LogLevel::Quiet {
                eprintln!("{}: {call} returned fmi2Warning", self.name);
            }
            echo(&self.name, &log, self.log_level);
            return Ok(());
        }
        Err(Error::Fmi {
            instance: self.name.clone(),
            fmu: self
                .fmu
                .description()
                .co_simulation
                .model_identifier
                .clone(),
            call: call.to_string(),
            status: if status == ffi::DISCARD {
                "fmi2Discard (the FMU could not complete the call; a fixed-step master cannot retry it)".to_string()
            } else {
                ffi::status_name(status).to_string()
            },
            log: log.iter().map(format_message).collect(),
        })
    }

    /// fmi2SetupExperiment (times in seconds).
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()> {
        let s = self.raw.setup_experiment(tolerance, start, stop);
        self.check("fmi2SetupExperiment", s)
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        let s = self.raw.enter_initialization_mode();
        self.check("fmi2EnterInitializationMode", s)
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        let s = self.raw.exit_initialization_mode();
        self.check("fmi2ExitInitializationMode", s)
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Result<()> {
        let s = self.raw.terminate();
        self.check("fmi2Terminate", s)
    }

    /// fmi2DoStep from `t` over `h` seconds (noSetFMUStatePriorToCurrentPoint = true).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        let s = self.raw.do_step(t, h);
        self.check("fmi2DoStep", s).map_err(|e| match e {
            Error::Fmi {
                instance,
                fmu,
                call,
                status,
                log,
            } => Error::Fmi {
                instance,
                fmu,
                call: format!("{call}(t={t}, h={h})"),
                status,
                log,
            },
            other => other,
        })
    }

    /// fmi2GetReal for several value references at once.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        let s = self.raw.get_real(vrs, out);
        self.check("fmi2GetReal", s)
    }

    /// fmi2SetReal for several value references at once.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        let s = self.raw.set_real(vrs, values);
        self.check("fmi2SetReal", s)
    }

    /// Reads one variable of any type.
    pub fn get(&mut self, var: &ScalarVariable) -> Result<Value> {
        let vr = [var.value_reference];
        match var.var_type {
            VarType::Real => {
                let mut v = [0.0];
                let s = self.raw.get_real(&vr, &mut v);
                self.check("fmi2GetReal", s)?;
                Ok(Value::Real(v[0]))
            }
            VarType::Integer | VarType::Enumeration => {
                let mut v = [0];
                let s = self.raw.get_integer(&vr, &mut v);
                self.check("fmi2GetInteger", s)?;
                Ok(Value::Integer(v[0]))
            }
            VarType::Boolean => {
                let mut v = [false];
                let s = self.raw.get_boolean(&vr, &mut v);
                self.check("fmi2GetBoolean", s)?;
                Ok(Value::Boolean(v[0]))
            }
            VarType::String => {
                let mut v = [String::new()];
                let s = self.raw.get_string(&vr, &mut v);
                self.check("fmi2GetString", s)?;
                let [text] = v;
                Ok(Value::String(text))
            }
        }
    }

    /// Writes one variable; the value's type must match the variable's.
    pub fn set(&mut self, var: &ScalarVariable, value: &Value) -> Result<()> {
        let vr = [var.value_reference];
        let mismatch = || {
            Error::Config(format!(
                "{}.{} is {}, cannot set it to {value:?}",
                self.name, var.name, var.var_type
            ))
        };
        match (var.var_type, value) {
            (VarType::Real, Value::Real(v)) => {
                let s = self.raw.set_real(&vr, &[*v]);
                self.check("fmi2SetReal", s)
            }
            (VarType::Integer | VarType::Enumeration, Value::Integer(v)) => {
                let s = self.raw.set_integer(&vr, &[*v]);
                self.check("fmi2SetInteger", s)
            }
            (VarType::Boolean, Value::Boolean(v)) => {
                let s = self.raw.set_boolean(&vr, &[*v]);
                self.check("fmi2SetBoolean", s)
            }
            (VarType::String, Value::String(v)) => {
                let c = CString::new(v.as_str()).map_err(|_| {
                    Error::Config(format!(
                        "{}.{}: the string contains a NUL character",
                        self.name, var.name
                    ))
                })?;
                let s = self.raw.set_string(&vr, &[c]);
                self.check("fmi2SetString", s)
            }
            _ => Err(mismatch()),
        }
    }
}
