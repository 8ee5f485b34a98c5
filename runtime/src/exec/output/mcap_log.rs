//! [`McapLog`]: the run's MCAP log, readable by Foxglove.
//!
//! Channels (message encoding `json`, schema encoding `jsonschema`):
//! `/joint_states` (`{t_s, position: [nq]}`, joint names in the channel metadata, every
//! `every` ticks), `/object_poses` (`{t_s, objects: [{name, xyz, quat_xyzw}]}`, same rate),
//! `/controller` (one message per controller switch: `{t_s, segment, controller,
//! transition, from_state, to_state}`), `/events` (world events and failures:
//! `{t_s, kind, text}`). Log times are simulated nanoseconds. The log is written into a
//! temporary file beside `run.mcap` and renamed over it once finished (summary and footer
//! written) when the run ends or the log is dropped: `run.mcap` is always a complete file,
//! also after a run stopped early.

use std::collections::BTreeMap;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::super::{ExecError, TickRecord};
use crate::files::AtomicFile;

const JOINT_SCHEMA: &str = r#"{"type":"object","properties":{"t_s":{"type":"number"},"position":{"type":"array","items":{"type":"number"}}},"required":["t_s","position"]}"#;
const POSES_SCHEMA: &str = r#"{"type":"object","properties":{"t_s":{"type":"number"},"objects":{"type":"array","items":{"type":"object","properties":{"name":{"type":"string"},"xyz":{"type":"array","items":{"type":"number"}},"quat_xyzw":{"type":"array","items":{"type":"number"}}}}}},"required":["t_s","objects"]}"#;
const SWITCH_SCHEMA: &str = r#"{"type":"object","properties":{"t_s":{"type":"number"},"segment":{"type":"integer"},"controller":{"type":"string"},"transition":{"type":"string"},"from_state":{"type":"string"},"to_state":{"type":"string"}},"required":["t_s","segment","controller"]}"#;
const EVENT_SCHEMA: &str = r#"{"type":"object","properties":{"t_s":{"type":"number"},"kind":{"type":"string"},"text":{"type":"string"}},"required":["t_s","kind","text"]}"#;

/// Topic names.
pub const TOPIC_JOINTS: &str = "/joint_states";
/// Topic of the object poses.
pub const TOPIC_OBJECTS: &str = "/object_poses";
/// Topic of the controller switches.
pub const TOPIC_CONTROLLER: &str = "/controller";
/// Topic of the world events and failures.
pub const TOPIC_EVENTS: &str = "/events";

#[derive(Serialize)]
struct JointMsg<'a> {
    t_s: f64,
    position: &'a [f64],
}

#[derive(Serialize)]
struct ObjectMsg<'a> {
    name: &'a str,
    xyz: [f64; 3],
    quat_xyzw: [f64; 4],
}

#[derive(Serialize)]
struct PosesMsg<'a> {
    t_s: f64,
    objects: &'a [ObjectMsg<'a>],
}

/// A controller switch, as logged.
#[derive(Serialize)]
pub struct SwitchMsg<'a> {
    /// Simulated time (s).
    pub t_s: f64,
    /// Executed-segment index.
    pub segment: usize,
    /// Controller.
    pub controller: &'a str,
    /// Transition.
    pub transition: &'a str,
    /// From state.
    pub from_state: &'a str,
    /// To state.
    pub to_state: &'a str,
}

#[derive(Serialize)]
struct EventMsg<'a> {
    t_s: f64,
    kind: &'a str,
    text: &'a str,
}

/// The MCAP writer.
pub struct McapLog {
    writer: Option<mcap::Writer<BufWriter<AtomicFile>>>,
    path: PathBuf,
    channels: [u16; 4],
    sequence: u32,
    every: usize,
    ticks: usize,
    buf: Vec<u8>,
}

impl McapLog {
    /// Creates the file and its channels; joint states and poses every `every` ticks.
    pub fn create(path: &Path, joint_names: &[String], every: usize) -> Result<McapLog, ExecError> {
        let err = |e: mcap::McapError| ExecError::Mcap {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let file = AtomicFile::create(path).map_err(|source| ExecError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let mut w = mcap::WriteOptions::new()
            .compression(None)
            .profile("")
            .create(BufWriter::new(file))
            .map_err(err)?;
        let mut channels = [0u16; 4];
        let mut joints_meta = BTreeMap::new();
        joints_meta.insert(
            "joint_names".to_string(),
            serde_json::to_string(joint_names).unwrap_or_default(),
        );
        let empty = BTreeMap::new();
        for (k, (topic, schema_name, schema, meta)) in [
            (
                TOPIC_JOINTS,
                "agimus.JointState",
                JOINT_SCHEMA,
                &joints_meta,
            ),
            (TOPIC_OBJECTS, "agimus.ObjectPoses", POSES_SCHEMA, &empty),
            (
                TOPIC_CONTROLLER,
                "agimus.ControllerSwitch",
                SWITCH_SCHEMA,
                &empty,
            ),
            (TOPIC_EVENTS, "agimus.Event", EVENT_SCHEMA, &empty),
        ]
        .into_iter()
        .enumerate()
        {
            let sid = w
                .add_schema(schema_name, "jsonschema", schema.as_bytes())
                .map_err(err)?;
            channels[k] = w.add_channel(sid, topic, "json", meta).map_err(err)?;
        }
        Ok(McapLog {
            writer: Some(w),
            path: path.to_path_buf(),
            channels,
            sequence: 0,
            every: every.max(1),
            ticks: 0,
            buf: Vec::with_capacity(4096),
        })
    }

    fn write(&mut self, channel: usize, t_s: f64) -> Result<(), ExecError> {
        let Some(w) = self.writer.as_mut() else {
            return Ok(());
        };
        self.sequence += 1;
        let time = (t_s.max(0.0) * 1e9) as u64;
        w.write_to_known_channel(
            &mcap::records::MessageHeader {
                channel_id: self.channels[channel],
                sequence: self.sequence,
                log_time: time,
                publish_time: time,
            },
            &self.buf,
        )
        .map_err(|e| ExecError::Mcap {
            path: self.path.clone(),
            message: e.to_string(),
        })
    }

    fn encode<T: Serialize>(&mut self, value: &T) -> Result<(), ExecError> {
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, value).map_err(|source| ExecError::Json {
            what: "MCAP message",
            source,
        })
    }

    /// Logs one tick (every `every`-th one).
    pub fn log_tick(&mut self, tick: &TickRecord<'_>) -> Result<(), ExecError> {
        self.ticks += 1;
        if (self.ticks - 1) % self.every != 0 {
            return Ok(());
        }
        self.encode(&JointMsg {
            t_s: tick.t_s,
            position: tick.q,
        })?;
        self.write(0, tick.t_s)?;
        let objects: Vec<ObjectMsg<'_>> = tick
            .objects
            .iter()
            .zip(tick.object_names)
            .map(|(x, name)| {
                let p = x.to_pose();
                ObjectMsg {
                    name,
                    xyz: p.xyz,
                    quat_xyzw: p.quat_xyzw,
                }
            })
            .collect();
        self.encode(&PosesMsg {
            t_s: tick.t_s,
            objects: &objects,
        })?;
        self.write(1, tick.t_s)
    }

    /// Logs a controller switch and flushes the chunk.
    pub fn log_switch(&mut self, msg: &SwitchMsg<'_>) -> Result<(), ExecError> {
        self.encode(msg)?;
        self.write(2, msg.t_s)?;
        if let Some(w) = self.writer.as_mut() {
            w.flush().map_err(|e| ExecError::Mcap {
                path: self.path.clone(),
                message: e.to_string(),
            })?;
        }
        Ok(())
    }

    /// Logs an event (world event or failure).
    pub fn log_event(&mut self, t_s: f64, kind: &str, text: &str) -> Result<(), ExecError> {
        self.encode(&EventMsg { t_s, kind, text })?;
        self.write(3, t_s)
    }

    /// Messages written so far.
    pub fn messages(&self) -> u32 {
        self.sequence
    }

    /// Writes the summary and the footer and renames the file into place (idempotent).
    pub fn finish(&mut self) -> Result<(), ExecError> {
        let Some(mut w) = self.writer.take() else {
            return Ok(());
        };
        let _ = w.finish().map_err(|e| ExecError::Mcap {
            path: self.path.clone(),
            message: e.to_string(),
        })?;
        let io = |source| ExecError::Io {
            path: self.path.clone(),
            source,
        };
        let mut file = w
            .into_inner()
            .into_inner()
            .map_err(|e| io(e.into_error()))?;
        file.commit().map_err(io)
    }
}

impl Drop for McapLog {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}
