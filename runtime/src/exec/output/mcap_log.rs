//! [`McapLog`]: the run's MCAP log in schemas the ecosystem reads — ROS 2 messages in CDR,
//! as `ros2 bag record` writes them, and Foxglove's own schemas (protobuf) for its 3D and
//! Log panels — written through the Foxglove SDK (a private [`foxglove::Context`] per log).
//!
//! Channels:
//! - `/joint_states`: `sensor_msgs/msg/JointState` (`cdr`, `ros2msg`) every `every` ticks:
//!   the name and position of every joint with one coordinate (revolute, prism., continuous;
//!   not mimic joints), in the model's order; header stamp = simulated time.
//! - `/tf`: `tf2_msgs/msg/TFMessage` at the same rate: `world` -> every link frame of the
//!   model that moves (robots, objects, environment bodies with joints; frame ids
//!   `<body>/<link>`); `/tf_static`, the same type once at time 0: `world` -> every link
//!   fixed in the world.
//! - `/frames`: `foxglove.FrameTransforms`, once at time 0: the gripper, handle and contact
//!   frames in their link's frame (rigid).
//! - `/scene`: `foxglove.SceneUpdate`, once at time 0: every link's geometry, locked to the
//!   link's frame ([`super::foxglove_scene`]), so the 3D panel shows the run moving.
//! - `/controller`: `foxglove.Log`, one message per controller switch.
//! - `/events`: `foxglove.Log`, estimates (info), world events (warning), failures (error).
//!
//! Without a model (a run's doubles), `/joint_states` names every coordinate and `/tf`
//! carries the objects' poses (`world` -> object name); `/frames` and `/scene` stay empty.
//! Log and publish times are simulated nanoseconds. The file is written beside `run.mcap`
//! and renamed over it once finished (summary and footer written) when the run ends or the
//! log is dropped: `run.mcap` is always a complete file, also after a run stopped early.
//! No allocation per tick once the log exists (the SDK's buffers aside).
//!
//! With [`LiveOptions`] the same channels are also served to Foxglove over WebSocket while
//! the run executes ([`LiveView`]: the start's messages latched, the ticks paced).

use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use foxglove::schemas::log::Level;
use foxglove::schemas::{FrameTransforms, Log, SceneUpdate, Timestamp};
use foxglove::{
    Channel, Context, Encode, FoxgloveError, McapWriterHandle, PartialMetadata, RawChannel, Schema,
};

use super::super::{ExecError, TickRecord};
use super::foxglove_scene::{scene_update, static_frames};
use super::live::{Latched, LiveOptions, LiveView};
use super::ros2_cdr::{encode_joint_state, encode_tf_message, split_time, RosType};
use super::ros2_cdr::{JOINT_STATE, TF_MESSAGE};
use crate::files::AtomicFile;
use crate::model::{forward_kinematics, update_frame_placements, Data, FrameKind, Model};

/// Topic of the joint states.
pub const TOPIC_JOINTS: &str = "/joint_states";
/// Topic of the link (and, without a model, object) transforms.
pub const TOPIC_TF: &str = "/tf";
/// Topic of the links fixed in the world.
pub const TOPIC_TF_STATIC: &str = "/tf_static";
/// Topic of the rigid extra frames (grippers, handles, contacts).
pub const TOPIC_FRAMES: &str = "/frames";
/// Topic of the scene geometry.
pub const TOPIC_SCENE: &str = "/scene";
/// Topic of the controller switches.
pub const TOPIC_CONTROLLER: &str = "/controller";
/// Topic of the world events and failures.
pub const TOPIC_EVENTS: &str = "/events";
/// The root frame of `/tf`.
pub const WORLD_FRAME: &str = "world";

/// A controller switch, as logged.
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

type Sink = BufWriter<ErrorLatch<AtomicFile>>;

/// The model's kinematics, for the link transforms.
struct Kinematics {
    model: Arc<Model>,
    data: Data,
    /// Indices of the link frames that move with a joint.
    links: Vec<usize>,
}

/// The MCAP writer.
pub struct McapLog {
    /// The SDK context the channels and the file's sink belong to.
    _context: Arc<Context>,
    handle: Option<McapWriterHandle<Sink>>,
    latch: Arc<Mutex<Option<std::io::Error>>>,
    path: PathBuf,
    joints: Arc<RawChannel>,
    tf: Arc<RawChannel>,
    controller: Channel<Log>,
    events: Channel<Log>,
    kinematics: Option<Kinematics>,
    live: Option<LiveView>,
    /// JointState names and their coordinates in q.
    joint_names: Vec<String>,
    joint_q: Vec<usize>,
    messages: u32,
    every: usize,
    ticks: usize,
    buf: Vec<u8>,
}

impl McapLog {
    /// Creates the file and its channels; joint states and transforms every `every` ticks.
    /// `q_names` names the coordinates (used without a model); with a `model` the scene and
    /// the rigid frames are written at once. With `live`, the log is also served over
    /// WebSocket ([`McapLog::live`]).
    pub fn create(
        path: &Path,
        q_names: &[String],
        model: Option<Arc<Model>>,
        every: usize,
        live: Option<&LiveOptions>,
    ) -> Result<McapLog, ExecError> {
        let file = AtomicFile::create(path).map_err(|source| ExecError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let latch = Arc::new(Mutex::new(None));
        let sink = BufWriter::new(ErrorLatch {
            inner: file,
            latch: latch.clone(),
        });
        let context = Context::new();
        let err = |e: FoxgloveError| ExecError::Mcap {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let options = mcap::WriteOptions::new().compression(None).profile("");
        let handle = context
            .mcap_writer_with_options(options)
            .create(sink)
            .map_err(err)?;
        let live = match live {
            Some(options) => {
                Some(
                    LiveView::start(&context, options).map_err(|source| ExecError::Live {
                        port: options.port,
                        source,
                    })?,
                )
            }
            None => None,
        };
        let ros = |topic: &str, ty: RosType| {
            context
                .channel_builder(topic)
                .message_encoding("cdr")
                .schema(Schema::new(ty.name, "ros2msg", ty.definition.as_bytes()))
                .build_raw()
                .map_err(err)
        };
        let joints = ros(TOPIC_JOINTS, JOINT_STATE)?;
        let tf = ros(TOPIC_TF, TF_MESSAGE)?;
        let tf_static = ros(TOPIC_TF_STATIC, TF_MESSAGE)?;
        let frames = (context.channel_builder(TOPIC_FRAMES))
            .build::<FrameTransforms>()
            .into_inner();
        let scene = (context.channel_builder(TOPIC_SCENE))
            .build::<SceneUpdate>()
            .into_inner();
        let controller = context.channel_builder(TOPIC_CONTROLLER).build::<Log>();
        let events = context.channel_builder(TOPIC_EVENTS).build::<Log>();
        let (joint_names, joint_q) = match &model {
            Some(m) => m
                .joints()
                .iter()
                .filter(|j| j.nq == 1)
                .map(|j| (j.name.clone(), j.idx_q))
                .unzip(),
            None => (q_names.to_vec(), (0..q_names.len()).collect()),
        };
        let mut log = McapLog {
            _context: context,
            handle: Some(handle),
            latch,
            path: path.to_path_buf(),
            joints,
            tf,
            controller,
            events,
            kinematics: None,
            live,
            joint_names,
            joint_q,
            messages: 0,
            every: every.max(1),
            ticks: 0,
            buf: Vec::with_capacity(4096),
        };
        if let Some(model) = model {
            let (update, problems) = scene_update(&model);
            log.log_static(frames, encoded(&static_frames(&model)));
            log.log_static(scene, encoded(&update));
            for p in problems {
                log.log_event(0.0, "scene", &p)?;
            }
            let is_link = |f: &&crate::model::Frame| f.kind == FrameKind::Link;
            let fixed = (model.frames().iter().filter(is_link))
                .filter(|f| f.parent_joint.is_none())
                .map(|f| (WORLD_FRAME, f.name.as_str(), f.placement));
            encode_tf_message(&mut log.buf, 0.0, fixed.collect::<Vec<_>>().into_iter());
            log.log_static(tf_static, log.buf.clone());
            let links = (model.frames().iter().enumerate())
                .filter(|(_, f)| f.kind == FrameKind::Link && f.parent_joint.is_some())
                .map(|(k, _)| k)
                .collect();
            log.kinematics = Some(Kinematics {
                data: Data::new(&model),
                model,
                links,
            });
        }
        log.check()?;
        Ok(log)
    }

    /// Logs a message of the start (time 0), latched for later live subscribers.
    fn log_static(&mut self, channel: Arc<RawChannel>, bytes: Vec<u8>) {
        channel.log_with_meta(&bytes, PartialMetadata::with_log_time(0u64));
        self.messages += 1;
        if let Some(live) = &self.live {
            live.latch(Latched { channel, bytes });
        }
    }

    /// The first write error since the last call, if any.
    fn check(&self) -> Result<(), ExecError> {
        let taken = self.latch.lock().ok().and_then(|mut e| e.take());
        match taken {
            Some(source) => Err(ExecError::Io {
                path: self.path.clone(),
                source,
            }),
            None => Ok(()),
        }
    }

    /// Logs the CDR message in `self.buf` on `/joint_states` or `/tf`.
    fn log_cdr(&mut self, joints: bool, t_s: f64) -> Result<(), ExecError> {
        let channel = if joints { &self.joints } else { &self.tf };
        channel.log_with_meta(&self.buf, PartialMetadata::with_log_time(nanos(t_s)));
        self.messages += 1;
        self.check()
    }

    /// Logs one tick (every `every`-th one).
    pub fn log_tick(&mut self, tick: &TickRecord<'_>) -> Result<(), ExecError> {
        self.ticks += 1;
        if (self.ticks - 1) % self.every != 0 || self.handle.is_none() {
            return Ok(());
        }
        if let Some(live) = &mut self.live {
            live.pace(tick.t_s);
        }
        let q = tick.q;
        encode_joint_state(
            &mut self.buf,
            tick.t_s,
            self.joint_names.iter().map(String::as_str),
            self.joint_q
                .iter()
                .map(|&i| q.get(i).copied().unwrap_or(f64::NAN)),
        );
        self.log_cdr(true, tick.t_s)?;
        match &mut self.kinematics {
            Some(k) if q.len() == k.model.nq() => {
                forward_kinematics(&k.model, &mut k.data, q);
                update_frame_placements(&k.model, &mut k.data);
                let (model, data) = (&k.model, &k.data);
                let transforms = k.links.iter().map(|&f| {
                    let name = model.frames()[f].name.as_str();
                    (WORLD_FRAME, name, data.frame_placements[f])
                });
                encode_tf_message(&mut self.buf, tick.t_s, transforms);
            }
            _ => {
                let transforms = (tick.objects.iter().zip(tick.object_names))
                    .map(|(x, name)| (WORLD_FRAME, name.as_str(), *x));
                encode_tf_message(&mut self.buf, tick.t_s, transforms);
            }
        }
        self.log_cdr(false, tick.t_s)
    }

    fn log_text(
        &mut self,
        on_controller: bool,
        t_s: f64,
        level: Level,
        name: &str,
        message: String,
    ) -> Result<(), ExecError> {
        if self.handle.is_none() {
            return Ok(());
        }
        let (sec, nsec) = split_time(t_s);
        let msg = Log {
            timestamp: Some(Timestamp::new(sec as u32, nsec)),
            level: level as i32,
            message,
            name: name.to_string(),
            file: String::new(),
            line: 0,
        };
        let channel = if on_controller {
            &self.controller
        } else {
            &self.events
        };
        channel.log_with_meta(&msg, PartialMetadata::with_log_time(nanos(t_s)));
        self.messages += 1;
        self.check()
    }

    /// Logs a controller switch and flushes the chunk.
    pub fn log_switch(&mut self, msg: &SwitchMsg<'_>) -> Result<(), ExecError> {
        let text = format!(
            "segment {}: controller `{}` (transition `{}`: `{}` -> `{}`)",
            msg.segment, msg.controller, msg.transition, msg.from_state, msg.to_state
        );
        self.log_text(true, msg.t_s, Level::Info, "supervisor", text)?;
        if let Some(h) = &self.handle {
            h.flush().map_err(|e| ExecError::Mcap {
                path: self.path.clone(),
                message: e.to_string(),
            })?;
        }
        self.check()
    }

    /// Logs an event: `kind` `failure` is an error, `estimate` an information, anything
    /// else (world events, scene problems) a warning.
    pub fn log_event(&mut self, t_s: f64, kind: &str, text: &str) -> Result<(), ExecError> {
        let level = match kind {
            "failure" => Level::Error,
            "estimate" => Level::Info,
            _ => Level::Warning,
        };
        self.log_text(false, t_s, level, kind, text.to_string())
    }

    /// The live view, when the log is served.
    pub fn live(&self) -> Option<&LiveView> {
        self.live.as_ref()
    }

    /// Messages written so far.
    pub fn messages(&self) -> u32 {
        self.messages
    }

    /// Writes the summary and the footer and renames the file into place (idempotent).
    pub fn finish(&mut self) -> Result<(), ExecError> {
        let Some(handle) = self.handle.take() else {
            return Ok(());
        };
        let writer = handle.close().map_err(|e| ExecError::Mcap {
            path: self.path.clone(),
            message: e.to_string(),
        });
        self.check()?;
        let io = |source| ExecError::Io {
            path: self.path.clone(),
            source,
        };
        let latch = writer?.into_inner().map_err(|e| io(e.into_error()))?;
        let mut file = latch.inner;
        file.commit().map_err(io)
    }
}

impl Drop for McapLog {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}

/// A Foxglove schema message in its wire encoding (protobuf).
fn encoded<T: Encode>(message: &T) -> Vec<u8> {
    let mut bytes = Vec::new();
    // Encoding into a growable buffer cannot run out of room.
    let _ = message.encode(&mut bytes);
    bytes
}

fn nanos(t_s: f64) -> u64 {
    (t_s.max(0.0) * 1e9).round() as u64
}

/// A writer that keeps a copy of its first error where the log can see it (the SDK logs
/// messages without returning write errors).
struct ErrorLatch<W> {
    inner: W,
    latch: Arc<Mutex<Option<std::io::Error>>>,
}

impl<W> ErrorLatch<W> {
    fn keep<T>(&self, r: std::io::Result<T>) -> std::io::Result<T> {
        if let Err(e) = &r {
            if let Ok(mut first) = self.latch.lock() {
                first.get_or_insert_with(|| std::io::Error::new(e.kind(), e.to_string()));
            }
        }
        r
    }
}

impl<W: Write> Write for ErrorLatch<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let r = self.inner.write(buf);
        self.keep(r)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        let r = self.inner.flush();
        self.keep(r)
    }
}

impl<W: Seek> Seek for ErrorLatch<W> {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        let r = self.inner.seek(pos);
        self.keep(r)
    }
}
