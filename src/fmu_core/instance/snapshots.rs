//! FMU states (`fmi2FMUstate`, `fmi3FMUState`): what a snapshot holds, the handles the
//! master gets, and restoring one.

use super::*;

/// What an FMU state (`fmi2FMUstate`, `fmi3FMUState`) holds: everything that determines the future.
#[derive(Clone, Serialize, Deserialize)]
pub struct Snapshot<M> {
    pub(crate) state: MachineState,
    pub(crate) time: f64,
    pub(crate) model: M,
    pub(crate) input_der: Vec<f64>,
    pub(crate) last_h: f64,
    pub(crate) prev_outputs: Vec<f64>,
    pub(crate) cur_outputs: Vec<f64>,
    pub(crate) input_der_active: bool,
    pub(crate) outputs_dirty: bool,
}

/// Handles of FMU states: a process-wide counter, so a handle is never reused (the handle
/// of a state freed with its instance cannot later name a state of another instance).
static NEXT_STATE_HANDLE: AtomicUsize = AtomicUsize::new(1);

impl<M: Model> Instance<M> {
    pub(crate) fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            state: self.state,
            time: self.time,
            model: self.model.clone(),
            input_der: self.input_der.clone(),
            last_h: self.last_h,
            prev_outputs: self.recorded_outputs().1.to_vec(),
            cur_outputs: self.recorded_outputs().0.to_vec(),
            input_der_active: self.input_der_active,
            outputs_dirty: self.outputs_dirty,
        }
    }

    /// Keep `snap` as a new FMU state of this instance; its handle for the master.
    pub(crate) fn add_state(&mut self, snap: Snapshot<M>) -> *mut c_void {
        let handle = NEXT_STATE_HANDLE.fetch_add(1, Ordering::Relaxed);
        self.states.insert(handle, snap);
        handle as *mut c_void
    }

    /// The FMU state behind `handle`, if this instance allocated it and it is not freed.
    pub(crate) fn state_of(&self, handle: *mut c_void, function: &str) -> CallResult<&Snapshot<M>> {
        self.states
            .get(&(handle as usize))
            .ok_or_else(|| Self::no_state(handle, function))
    }

    /// As [`Self::state_of`], to overwrite it.
    pub(crate) fn state_mut(
        &mut self,
        handle: *mut c_void,
        function: &str,
    ) -> CallResult<&mut Snapshot<M>> {
        self.states
            .get_mut(&(handle as usize))
            .ok_or_else(|| Self::no_state(handle, function))
    }

    /// Free the FMU state behind `handle`.
    pub(crate) fn free_state(&mut self, handle: *mut c_void, f: &str) -> CallResult<()> {
        match self.states.remove(&(handle as usize)) {
            Some(_) => Ok(()),
            None => Err(Self::no_state(handle, f)),
        }
    }

    #[cold]
    fn no_state(handle: *mut c_void, function: &str) -> String {
        format!(
            "{function}: FMUstate {handle:p} is not a state of this instance (freed, or from another instance)"
        )
    }

    /// `fmi2SetFMUstate`, `fmi3SetFMUState`: make the FMU state behind `handle` the current one.
    pub(crate) fn restore(&mut self, handle: *mut c_void, f: &str) -> CallResult<()> {
        let s = self
            .states
            .get(&(handle as usize))
            .ok_or_else(|| Self::no_state(handle, f))?;
        if s.input_der.len() != self.input_der.len() {
            return Err(format!("{f}: state belongs to another model"));
        }
        if matches!(s.state, MachineState::Fatal) {
            return Err(format!("{f}: cannot restore a fatal state"));
        }
        self.state = s.state;
        self.time = s.time;
        self.model.clone_from(&s.model);
        self.input_der.copy_from_slice(&s.input_der);
        self.last_h = s.last_h;
        let recorded = (s.cur_outputs.clone(), s.prev_outputs.clone());
        self.input_der_active = s.input_der_active;
        self.input_der_bits = s.input_der.iter().any(|d| d.to_bits() != 0);
        self.outputs_dirty = s.outputs_dirty;
        // A state saved before initialization is not initialized; any other was (an Error
        // state saved after a failed initialization re-derives its outputs by initializing,
        // which fails again with the reason).
        self.initialized = !matches!(
            s.state,
            MachineState::Instantiated | MachineState::InitializationMode
        );
        self.restore_recorded(&recorded.0, &recorded.1);
        Ok(())
    }
}
