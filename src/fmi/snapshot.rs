//! FMU states: what fmi2GetFMUstate captures, and the byte format of
//! fmi2SerializeFMUstate.
//!
//! Format (all integers little-endian):
//! `MAGIC` (8 bytes) · format version (u32) · variable-table digest (64 ASCII
//! hex) · payload length (u64) · payload (postcard, serde) · SHA-256 of the
//! payload (32 bytes). A blob with another magic, version or table, a length
//! that does not match, or a checksum that does not agree is refused.

use super::state_machine::State;
use crate::core::math::Real;
use crate::fmi::variables::TABLE_DIGEST;
use crate::observables::Observables;
use crate::output::vtk::VtkSeries;
use crate::scene::Scene;
use crate::simulation::RunState;
use sha2::{Digest, Sha256};

/// First bytes of a serialised state.
pub const MAGIC: &[u8; 8] = b"MPLDDFS\0";
/// Version of the byte format; raise it when [`Snapshot`] changes.
pub const FORMAT_VERSION: u32 = 8;

/// Everything an instance needs to continue from a point of its run.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Snapshot {
    /// The FMI state.
    pub state: State,
    /// The scene with every parameter and input as set.
    pub scene: Scene,
    /// fmi2SetupExperiment's start time, s.
    pub start_time: Real,
    /// fmi2SetupExperiment's stop time, s, if defined.
    pub stop_time: Option<Real>,
    /// Communication time, s.
    pub time: Real,
    /// The run, once initialisation is done.
    pub run: Option<RunSnapshot>,
    /// Whether the unit asked to terminate.
    pub terminated: bool,
    /// End of the last completed step, s.
    pub last_successful_time: Real,
}

/// A run's part of a [`Snapshot`].
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunSnapshot {
    /// Points, clock and inputs.
    pub state: RunState,
    /// Outputs as last measured.
    pub observables: Observables,
    /// ParaView series, when written.
    pub vtk: Option<VtkSeries>,
}

const HEADER: usize = 8 + 4 + 64 + 8;

/// The bytes of `snapshot`.
pub fn serialize(snapshot: &Snapshot) -> Result<Vec<u8>, String> {
    let payload =
        postcard::to_stdvec(snapshot).map_err(|e| format!("cannot serialise the state: {e}"))?;
    let mut bytes = Vec::with_capacity(HEADER + payload.len() + 32);
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(TABLE_DIGEST.as_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&payload);
    bytes.extend_from_slice(&Sha256::digest(&payload));
    Ok(bytes)
}

/// The snapshot in `bytes`, or why they are not one.
pub fn deserialize(bytes: &[u8]) -> Result<Snapshot, String> {
    if bytes.len() < HEADER + 32 {
        return Err(format!(
            "serialised state of {} bytes is too short (at least {} expected)",
            bytes.len(),
            HEADER + 32
        ));
    }
    if &bytes[..8] != MAGIC {
        return Err("serialised state does not start with the mpldd marker".into());
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap());
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialised state has format version {version}; this build reads version {FORMAT_VERSION}"
        ));
    }
    if &bytes[12..76] != TABLE_DIGEST.as_bytes() {
        return Err("serialised state comes from a build with another variable table".into());
    }
    let length = u64::from_le_bytes(bytes[76..84].try_into().unwrap());
    let expected = (HEADER as u64)
        .checked_add(length)
        .and_then(|l| l.checked_add(32));
    if expected != Some(bytes.len() as u64) {
        return Err(format!(
            "serialised state is {} bytes, its header announces a payload of {length} bytes",
            bytes.len()
        ));
    }
    let payload = &bytes[HEADER..bytes.len() - 32];
    if Sha256::digest(payload).as_slice() != &bytes[bytes.len() - 32..] {
        return Err("serialised state is corrupt: its checksum does not match".into());
    }
    postcard::from_bytes(payload).map_err(|e| format!("serialised state does not decode: {e}"))
}
