//! [`LiveView`]: the run served to Foxglove over its WebSocket protocol while it executes.
//!
//! The server (the Foxglove SDK's) listens on `127.0.0.1` only and shares the MCAP log's
//! [`Context`], so a connected client receives exactly the channels and messages of
//! `run.mcap` (see [`super::McapLog`]) as they are written. Contract:
//! - Messages written once at the start (`/scene`, `/frames`, `/tf_static`) are *latched*:
//!   each is sent again to every client that subscribes to its topic later.
//! - [`LiveView::pace`] holds the run so that simulated time advances at `speed` simulated
//!   seconds per wall second. A run that falls behind (planning, recovery) does not race to
//!   catch up: the pacing restarts from the late tick.
//! - The server advertises the `time` capability and broadcasts the simulated time
//!   (nanoseconds), which Foxglove shows as the current time.
//! - [`LiveView::wait_for_viewer`] blocks until a client subscribes to `/joint_states` or the
//!   stop flag is raised.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

use foxglove::websocket::{Capability, ChannelView, Client, ServerListener};
use foxglove::{Context, PartialMetadata, RawChannel, WebSocketServer, WebSocketServerHandle};

use super::mcap_log::TOPIC_JOINTS;
use crate::exec::WallPacer;
use crate::stop::StopFlag;

/// How the run is served live.
#[derive(Clone, Debug, PartialEq)]
pub struct LiveOptions {
    /// TCP port on 127.0.0.1 (0: any free port; the bound one is [`LiveView::port`]).
    pub port: u16,
    /// Simulated seconds per wall second (1: real time).
    pub speed: f64,
}

impl Default for LiveOptions {
    fn default() -> Self {
        LiveOptions {
            port: 8765,
            speed: 1.0,
        }
    }
}

/// A message sent at the start and again to each later subscriber of its channel.
pub(super) struct Latched {
    pub channel: Arc<RawChannel>,
    pub bytes: Vec<u8>,
}

/// What the server's callbacks share with the run.
#[derive(Default)]
struct Shared {
    latched: Mutex<Vec<Latched>>,
    /// Latest simulated time (ns), the log time of a latched message sent late.
    now_ns: AtomicU64,
    /// Whether some client subscribed to the joint states.
    watched: Mutex<bool>,
    watched_changed: Condvar,
}

struct Listener(Arc<Shared>);

impl ServerListener for Listener {
    fn on_subscribe(&self, client: Client, channel: ChannelView) {
        let Some(sink) = client.sink_id() else {
            return;
        };
        let at = PartialMetadata::with_log_time(self.0.now_ns.load(Ordering::Relaxed));
        if let Ok(latched) = self.0.latched.lock() {
            for m in latched.iter().filter(|m| m.channel.id() == channel.id()) {
                m.channel.log_with_meta_to_sink(&m.bytes, at, Some(sink));
            }
        }
        if channel.topic() == TOPIC_JOINTS {
            if let Ok(mut watched) = self.0.watched.lock() {
                *watched = true;
                self.0.watched_changed.notify_all();
            }
        }
    }
}

/// The live server of one run.
pub struct LiveView {
    /// Taken when the view is dropped, to stop the server.
    server: Option<WebSocketServerHandle>,
    shared: Arc<Shared>,
    speed: f64,
    pacer: WallPacer,
    /// Simulated time of the last paced tick (s).
    last_t_s: Option<f64>,
}

/// How far behind its pace a run may fall before the pacing restarts from where it is (s).
const MAX_LAG_S: f64 = 0.25;

impl LiveView {
    /// Starts the server on `127.0.0.1:options.port` over `context`.
    pub(super) fn start(
        context: &Arc<Context>,
        options: &LiveOptions,
    ) -> Result<LiveView, foxglove::FoxgloveError> {
        let shared = Arc::new(Shared::default());
        let server = WebSocketServer::new()
            .name("agimus run")
            .bind("127.0.0.1", options.port)
            .capabilities([Capability::Time])
            .listener(Arc::new(Listener(shared.clone())))
            .context(context)
            .start_blocking()?;
        Ok(LiveView {
            server: Some(server),
            shared,
            speed: if options.speed > 0.0 {
                options.speed
            } else {
                1.0
            },
            pacer: WallPacer::new(Duration::from_secs_f64(MAX_LAG_S)),
            last_t_s: None,
        })
    }

    /// The port the server listens on.
    pub fn port(&self) -> u16 {
        self.server.as_ref().map_or(0, |s| s.port())
    }

    /// Sends `message` to every later subscriber of its channel too.
    pub(super) fn latch(&self, message: Latched) {
        if let Ok(mut latched) = self.shared.latched.lock() {
            latched.push(message);
        }
    }

    /// Blocks until a client subscribes to `/joint_states` (true) or `stop` is raised
    /// (false).
    pub fn wait_for_viewer(&self, stop: &StopFlag) -> bool {
        let Ok(mut watched) = self.shared.watched.lock() else {
            return false;
        };
        while !*watched {
            if stop.is_raised() {
                return false;
            }
            let step = Duration::from_millis(50);
            match self.shared.watched_changed.wait_timeout(watched, step) {
                Ok((w, _)) => watched = w,
                Err(_) => return false,
            }
        }
        true
    }

    /// Holds the caller until simulated time `t_s` is due, and broadcasts it.
    pub fn pace(&mut self, t_s: f64) {
        let nanos = (t_s.max(0.0) * 1e9).round() as u64;
        self.shared.now_ns.store(nanos, Ordering::Relaxed);
        if let Some(server) = &self.server {
            server.broadcast_time(nanos);
        }
        match self.last_t_s.replace(t_s) {
            // Simulated time went back (a new run of the clock): the schedule restarts.
            Some(last) if t_s < last => self.pacer.restart(),
            Some(last) => self
                .pacer
                .wait(Duration::from_secs_f64((t_s - last) / self.speed)),
            None => self.pacer.wait(Duration::ZERO),
        }
    }
}

impl Drop for LiveView {
    fn drop(&mut self) {
        // Clients are told the server is going; the shutdown itself is not awaited.
        if let Some(server) = self.server.take() {
            drop(server.stop());
        }
    }
}
