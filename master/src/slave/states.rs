//! FMU states of a [`Slave`]: save, restore, serialize (`fmi2GetFMUstate` ... /
//! `fmi3GetFMUState` ...).

use std::ffi::c_void;

use fmi::fmi2::binding as b2;

use super::{Api, Slave};
use crate::{Error, Status};

/// A saved FMU state of one [`Slave`] (an index into the slave's list; freed with it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FmuState(usize);

impl Slave {
    /// Save the current state (`fmi2GetFMUstate` / `fmi3GetFMUState`).
    pub fn get_state(&mut self) -> Result<FmuState, Error> {
        require!(self, fmi2GetFMUstate, fmi3GetFMUState);
        let mut state: *mut c_void = std::ptr::null_mut();
        let p = &mut state as *mut *mut c_void;
        call!(self, c => fmi2GetFMUstate(c, p), fmi3GetFMUState(c, p))?;
        if state.is_null() {
            let f = self.pick("fmi2GetFMUstate", "fmi3GetFMUState");
            return Err(Error::new(&self.name, f, "the FMU returned a NULL state"));
        }
        self.states.push(state);
        Ok(FmuState(self.states.len() - 1))
    }

    /// Overwrite a saved state with the current one, reusing its memory.
    pub fn update_state(&mut self, state: FmuState) -> Result<Status, Error> {
        require!(self, fmi2GetFMUstate, fmi3GetFMUState);
        let f = self.pick("fmi2GetFMUstate", "fmi3GetFMUState");
        let mut ptr = *self.state_mut(state, f)?;
        let p = &mut ptr as *mut *mut c_void;
        let s = call!(self, c => fmi2GetFMUstate(c, p), fmi3GetFMUState(c, p));
        self.states[state.0] = ptr;
        s
    }

    /// Restore a saved state (`fmi2SetFMUstate` / `fmi3SetFMUState`).
    pub fn set_state(&mut self, state: FmuState) -> Result<Status, Error> {
        require!(self, fmi2SetFMUstate, fmi3SetFMUState);
        let f = self.pick("fmi2SetFMUstate", "fmi3SetFMUState");
        let ptr = *self.state_mut(state, f)?;
        call!(self, c => fmi2SetFMUstate(c, ptr), fmi3SetFMUState(c, ptr))
    }

    /// The bytes of a saved state (`SerializedFMUstateSize` + `SerializeFMUstate`).
    pub fn serialize_state(&mut self, state: FmuState) -> Result<Vec<u8>, Error> {
        require!(self, fmi2SerializeFMUstate, fmi3SerializeFMUState);
        require!(self, fmi2SerializedFMUstateSize, fmi3SerializedFMUStateSize);
        let f = self.pick("fmi2SerializeFMUstate", "fmi3SerializeFMUState");
        let ptr = *self.state_mut(state, f)?;
        let mut size = 0usize;
        let ps = &mut size as *mut usize;
        call!(self, c => fmi2SerializedFMUstateSize(c, ptr, ps),
            fmi3SerializedFMUStateSize(c, ptr, ps))?;
        let mut bytes = vec![0u8; size];
        let pb = bytes.as_mut_ptr();
        call!(self, c => fmi2SerializeFMUstate(c, ptr, pb as *mut b2::fmi2Byte, size),
            fmi3SerializeFMUState(c, ptr, pb, size))?;
        Ok(bytes)
    }

    /// A saved state from bytes of [`Slave::serialize_state`] (`DeSerializeFMUstate`).
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<FmuState, Error> {
        require!(self, fmi2DeSerializeFMUstate, fmi3DeserializeFMUState);
        let mut state: *mut c_void = std::ptr::null_mut();
        let (pb, n, p) = (bytes.as_ptr(), bytes.len(), &mut state as *mut *mut c_void);
        call!(self, c => fmi2DeSerializeFMUstate(c, pb as *const b2::fmi2Byte, n, p),
            fmi3DeserializeFMUState(c, pb, n, p))?;
        if state.is_null() {
            let f = self.pick("fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState");
            return Err(Error::new(&self.name, f, "the FMU returned a NULL state"));
        }
        self.states.push(state);
        Ok(FmuState(self.states.len() - 1))
    }

    fn state_mut(
        &mut self,
        state: FmuState,
        function: &'static str,
    ) -> Result<&mut *mut c_void, Error> {
        let name = &self.name;
        self.states
            .get_mut(state.0)
            .ok_or_else(|| Error::new(name, function, format!("no saved state #{}", state.0)))
    }
}
