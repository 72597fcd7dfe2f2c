//! Serialized FMU states (`fmi2SerializeFMUstate`, `fmi3SerializeFMUState` and their
//! inverses): one format for both FMI versions, since the snapshot is the same.

use super::CallResult;
use super::instance::Snapshot;
use crate::model::{Model, VarStore};

/// Header of serialized FMU states: magic, format version, GUID length and GUID, then a
/// 64-bit FNV-1a checksum of the body, then the postcard body. The checksum makes a
/// corrupted buffer (a flipped bit in a float, which postcard would decode silently) an
/// error instead of a wrong state.
pub(crate) const STATE_MAGIC: &[u8; 8] = b"SUSPFMU\0";
/// Version 3: the body components serialize their exact stepper (matrices and the cached
/// discretization of the last step size) and output cache, which version 2 skipped.
/// Version 4: the stiff components save one form (`physics::stiff::Stepped`: the model with
/// its inputs over the step, the options, the integrator state), and the variable stores nest
/// their signal blocks.
/// Version 5: the strut's inputs saved in the FMU's order of its signal block, and its
/// `suspension_model` as the enumeration's variant instead of an integer.
pub(crate) const STATE_FORMAT_VERSION: u32 = 5;

fn checksum(body: &[u8]) -> u64 {
    crate::model::fnv1a64(body, crate::model::FNV1A64_OFFSET_BASIS)
}

pub(crate) fn serialize_snapshot<M: Model>(s: &Snapshot<M>, f: &str) -> CallResult<Vec<u8>> {
    let guid = crate::model::guid::<M>();
    let mut out = Vec::with_capacity(128);
    out.extend_from_slice(STATE_MAGIC);
    out.extend_from_slice(&STATE_FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    let body = postcard::to_stdvec(s).map_err(|e| format!("{f}: {e}"))?;
    out.extend_from_slice(&checksum(&body).to_le_bytes());
    out.extend_from_slice(&body);
    Ok(out)
}

pub(crate) fn deserialize_snapshot<M: Model>(bytes: &[u8], f: &str) -> CallResult<Snapshot<M>> {
    let guid = crate::model::guid::<M>();
    let header = STATE_MAGIC.len() + 8;
    if bytes.len() < header || &bytes[..STATE_MAGIC.len()] != STATE_MAGIC {
        return Err(format!(
            "{f}: {} bytes are not a serialized state of this FMU",
            bytes.len()
        ));
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap_or_default());
    if version != STATE_FORMAT_VERSION {
        return Err(format!(
            "{f}: state format version {version}, this FMU reads version {STATE_FORMAT_VERSION}"
        ));
    }
    let glen = u32::from_le_bytes(bytes[12..16].try_into().unwrap_or_default()) as usize;
    let Some(g) = bytes.get(16..16usize.saturating_add(glen)) else {
        return Err(format!("{f}: truncated state"));
    };
    if g != guid.as_bytes() {
        return Err(format!(
            "{f}: state was saved by an FMU with GUID {}, this FMU is {guid}",
            String::from_utf8_lossy(g)
        ));
    }
    let rest = &bytes[16 + glen..];
    let Some((sum, body)) = rest.split_first_chunk::<8>() else {
        return Err(format!("{f}: truncated state"));
    };
    if u64::from_le_bytes(*sum) != checksum(body) {
        return Err(format!("{f}: corrupted state (checksum mismatch)"));
    }
    let (snap, rest): (Snapshot<M>, &[u8]) =
        postcard::take_from_bytes(body).map_err(|e| format!("{f}: corrupted state ({e})"))?;
    if !rest.is_empty() {
        return Err(format!(
            "{f}: {} trailing bytes after the state",
            rest.len()
        ));
    }
    if snap.input_der.len() != M::Vars::vars().len() || !snap.time.is_finite() {
        return Err(format!("{f}: corrupted state (inconsistent contents)"));
    }
    Ok(snap)
}
