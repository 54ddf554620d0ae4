//! The model driver behind every instance: variable values, sub-stepping on a fixed internal
//! grid, and FMU state snapshots, for any [`Model`], behind the object-safe [`Engine`] trait.

use crate::models::Model;
use model_description::ModelSpec;
use serde::{Deserialize, Serialize};
use std::any::Any;

/// Magic bytes at the start of a serialised FMU state.
const STATE_MAGIC: &[u8; 16] = b"AIRMOTOR-STATE\0\0";
/// Version of the serialised FMU state format.
pub const STATE_FORMAT_VERSION: u32 = 1;

/// A model with its values and clock, type-erased for the FMI glue.
pub trait Engine: Any {
    /// The model's interface.
    fn spec(&self) -> &'static ModelSpec;
    /// Current value of every variable, by value reference.
    fn values(&self) -> &[f64];
    /// Stores a value that the glue has already checked.
    fn set_value(&mut self, vr: usize, value: f64);
    /// Records the experiment's start and stop time.
    fn setup(&mut self, start_time: f64, stop_time: Option<f64>);
    /// The start time and, if defined, the stop time.
    fn experiment(&self) -> (f64, Option<f64>);
    /// Builds the model at rest from the current parameters and computes its outputs.
    fn build(&mut self) -> Result<(), String>;
    /// Whether parameters changed since the last build.
    fn needs_build(&self) -> bool;
    /// Current model time.
    fn time(&self) -> f64;
    /// Advances from `t` by `h`, collecting event messages.
    fn do_step(&mut self, t: f64, h: f64, events: &mut Vec<&'static str>) -> Result<(), String>;
    /// Back to the freshly instantiated values.
    fn reset(&mut self);
    /// A copy of the whole engine.
    fn snapshot(&self) -> Box<dyn Engine>;
    /// Replaces this engine's contents by a snapshot of the same model.
    fn restore(&mut self, from: &dyn Engine) -> Result<(), String>;
    /// The engine as bytes: magic, format version, the caller's tag byte, token, payload.
    fn encode(&self, tag: u8) -> Vec<u8>;
    /// An engine of the same model, and the tag, from bytes written by [`Engine::encode`].
    fn decode(&self, bytes: &[u8]) -> Result<(Box<dyn Engine>, u8), String>;
    /// For downcasting in `restore`.
    fn as_any(&self) -> &dyn Any;
}

/// The engine of model `M`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Core<M: Model> {
    values: Vec<f64>,
    model: Option<M>,
    start_time: f64,
    stop_time: Option<f64>,
    time: f64,
    /// Index of the last internal grid point reached.
    grid: u64,
    /// Whether `time` sits on grid point `grid`.
    on_grid: bool,
    /// Parameters changed since the model was built.
    dirty: bool,
}

impl<M: Model> Default for Core<M> {
    fn default() -> Self {
        Self::new()
    }
}

impl<M: Model> Core<M> {
    /// A fresh engine with the start values of the spec.
    pub fn new() -> Self {
        Core {
            values: M::spec().start_values(),
            model: None,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            grid: 0,
            on_grid: true,
            dirty: true,
        }
    }

    fn write_outputs(&mut self) {
        self.values[0] = self.time;
        if let Some(model) = &self.model {
            model.write_outputs(&mut self.values);
        }
    }
}

impl<M: Model> Engine for Core<M> {
    fn spec(&self) -> &'static ModelSpec {
        M::spec()
    }

    fn values(&self) -> &[f64] {
        &self.values
    }

    fn set_value(&mut self, vr: usize, value: f64) {
        let v = &M::spec().variables[vr];
        if v.causality != model_description::Causality::Input {
            self.dirty = true;
        }
        self.values[vr] = value;
    }

    fn setup(&mut self, start_time: f64, stop_time: Option<f64>) {
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.time = start_time;
        self.values[0] = start_time;
    }

    fn experiment(&self) -> (f64, Option<f64>) {
        (self.start_time, self.stop_time)
    }

    fn build(&mut self) -> Result<(), String> {
        self.model = Some(M::new(&self.values)?);
        self.time = self.start_time;
        self.grid = 0;
        self.on_grid = true;
        self.dirty = false;
        self.write_outputs();
        Ok(())
    }

    fn needs_build(&self) -> bool {
        self.dirty || self.model.is_none()
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn do_step(&mut self, t: f64, h: f64, events: &mut Vec<&'static str>) -> Result<(), String> {
        let Core {
            values,
            model,
            start_time,
            grid,
            on_grid,
            ..
        } = self;
        let model = model.as_mut().ok_or("the model is not initialised")?;
        let dt = model.internal_step();
        let t_end = t + h;
        // Points closer than this to a grid point are taken as on it (rounding of t + h).
        let tol = 1e-9 * dt;
        let mut now = t;
        while t_end - now > tol {
            let next = *start_time + (*grid + 1) as f64 * dt;
            let index = on_grid.then_some(*grid);
            if next <= t_end + tol {
                model.step(values, next - now, index, events);
                *grid += 1;
                *on_grid = true;
                now = next;
            } else {
                model.step(values, t_end - now, index, events);
                *on_grid = false;
                now = t_end;
            }
        }
        self.time = t_end;
        self.write_outputs();
        if let Some(v) = self.values.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "the model produced a non-finite value for `{}` at t = {t_end}",
                M::spec().variables[v].name
            ));
        }
        Ok(())
    }

    fn reset(&mut self) {
        *self = Core::new();
    }

    fn snapshot(&self) -> Box<dyn Engine> {
        Box::new(self.clone())
    }

    fn restore(&mut self, from: &dyn Engine) -> Result<(), String> {
        let other = from.as_any().downcast_ref::<Core<M>>().ok_or_else(|| {
            format!(
                "the FMU state is not one of model {}",
                M::spec().model_identifier
            )
        })?;
        *self = other.clone();
        Ok(())
    }

    fn encode(&self, tag: u8) -> Vec<u8> {
        let token = M::spec().token();
        let mut bytes = Vec::new();
        bytes.extend_from_slice(STATE_MAGIC);
        bytes.extend_from_slice(&STATE_FORMAT_VERSION.to_le_bytes());
        bytes.push(tag);
        bytes.extend_from_slice(&(token.len() as u32).to_le_bytes());
        bytes.extend_from_slice(token.as_bytes());
        // Serialising plain data to JSON cannot fail.
        bytes.extend(serde_json::to_vec(self).unwrap_or_default());
        bytes
    }

    fn decode(&self, bytes: &[u8]) -> Result<(Box<dyn Engine>, u8), String> {
        let spec = M::spec();
        let rest = bytes
            .strip_prefix(STATE_MAGIC.as_slice())
            .ok_or("the bytes are not a serialised airmotor FMU state (bad magic)")?;
        let word = |b: &[u8]| -> Result<u32, String> {
            let w: [u8; 4] = b
                .get(..4)
                .and_then(|s| s.try_into().ok())
                .ok_or("the serialised FMU state is truncated")?;
            Ok(u32::from_le_bytes(w))
        };
        let version = word(rest)?;
        if version != STATE_FORMAT_VERSION {
            return Err(format!(
                "the serialised FMU state has format version {version}; this FMU reads version {STATE_FORMAT_VERSION}"
            ));
        }
        let tag = *rest.get(4).ok_or("the serialised FMU state is truncated")?;
        let rest = &rest[5..];
        let len = word(rest)? as usize;
        let token = rest
            .get(4..4 + len)
            .ok_or("the serialised FMU state is truncated")?;
        if token != spec.token().as_bytes() {
            return Err(format!(
                "the serialised FMU state belongs to another model or interface ({}); this is {} {}",
                String::from_utf8_lossy(token),
                spec.model_identifier,
                spec.token()
            ));
        }
        let core: Core<M> = serde_json::from_slice(&rest[4 + len..])
            .map_err(|e| format!("the serialised FMU state is damaged: {e}"))?;
        if core.values.len() != spec.variables.len() {
            return Err("the serialised FMU state has the wrong number of variables".into());
        }
        Ok((Box::new(core), tag))
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}
