//! Asynchronous scene loading on worker threads, so a frame loop never blocks on file I/O.
//! Per request the events arrive in this order: `SceneLoaded` (textures all `None`), then one
//! `TextureLoaded` (or `Failed`, naming the image) per texture, then `Done`. A scene that fails
//! to load gives `Failed` then `Done`.
#![deny(unsafe_code)]

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crossbeam_channel::{Receiver, Sender};

use super::load::{decode_texture_caught, load_scene, PendingTexture};
use super::scene::Scene;
use super::texture::TextureData;

#[derive(Debug)]
pub enum AssetEvent {
    SceneLoaded { request: u64, path: PathBuf, scene: Scene },
    TextureLoaded { request: u64, index: usize, texture: TextureData },
    Failed { request: u64, path: PathBuf, error: String },
    Done { request: u64 },
}

impl AssetEvent {
    pub fn request(&self) -> u64 {
        match self {
            AssetEvent::SceneLoaded { request, .. }
            | AssetEvent::TextureLoaded { request, .. }
            | AssetEvent::Failed { request, .. }
            | AssetEvent::Done { request } => *request,
        }
    }
}

enum Job {
    Scene { request: u64, path: PathBuf },
    Texture { request: u64, pending: PendingTexture, remaining: Arc<AtomicUsize> },
    Shutdown,
}

/// Counts jobs queued or running; `wait_idle` waits for zero.
#[derive(Default)]
struct Busy {
    count: Mutex<usize>,
    zero: Condvar,
}

impl Busy {
    fn add(&self, n: usize) {
        if let Ok(mut c) = self.count.lock() {
            *c += n;
        }
    }
    fn done(&self) {
        if let Ok(mut c) = self.count.lock() {
            *c = c.saturating_sub(1);
            if *c == 0 {
                self.zero.notify_all();
            }
        }
    }
}

struct Shared {
    jobs: Sender<Job>,
    events: Sender<AssetEvent>,
    busy: Busy,
    shutdown: AtomicBool,
}

pub struct AssetLoader {
    shared: Arc<Shared>,
    events: Receiver<AssetEvent>,
    next: AtomicU64,
    workers: Vec<JoinHandle<()>>,
}

fn send(shared: &Shared, e: AssetEvent) {
    // the receiver only disappears when the loader is dropped; nothing to do then
    let _ = shared.events.send(e);
}

fn run_job(shared: &Shared, job: Job) {
    match job {
        Job::Shutdown => {}
        Job::Scene { request, path } => {
            // With `no-panic-catch` (test builds) a panic propagates and fails the test.
            let loaded = if cfg!(feature = "no-panic-catch") {
                Ok(load_scene(&path))
            } else {
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| load_scene(&path)))
            };
            match loaded {
                Ok(Ok((scene, pending))) => {
                    send(shared, AssetEvent::SceneLoaded { request, path: path.clone(), scene });
                    if pending.is_empty() {
                        send(shared, AssetEvent::Done { request });
                        return;
                    }
                    let remaining = Arc::new(AtomicUsize::new(pending.len()));
                    shared.busy.add(pending.len());
                    for p in pending {
                        let job = Job::Texture { request, pending: p, remaining: remaining.clone() };
                        if shared.jobs.send(job).is_err() {
                            shared.busy.done();
                        }
                    }
                }
                Ok(Err(e)) => {
                    send(shared, AssetEvent::Failed { request, path: e.path().to_path_buf(), error: e.to_string() });
                    send(shared, AssetEvent::Done { request });
                }
                Err(_) => {
                    let error = format!("{}: loader panicked", path.display());
                    send(shared, AssetEvent::Failed { request, path, error });
                    send(shared, AssetEvent::Done { request });
                }
            }
        }
        Job::Texture { request, pending, remaining } => {
            match decode_texture_caught(&pending) {
                Ok(texture) => send(shared, AssetEvent::TextureLoaded { request, index: pending.index, texture }),
                // the failing file (the image); the message names the scene file too
                Err(e) => send(shared, AssetEvent::Failed { request, path: e.referenced().unwrap_or(e.path()).to_path_buf(), error: e.to_string() }),
            }
            if remaining.fetch_sub(1, Ordering::AcqRel) == 1 {
                send(shared, AssetEvent::Done { request });
            }
        }
    }
}

impl AssetLoader {
    /// Starts `workers` threads (at least 1).
    pub fn new(workers: usize) -> Self {
        let (jobs_tx, jobs_rx) = crossbeam_channel::unbounded::<Job>();
        let (ev_tx, ev_rx) = crossbeam_channel::unbounded();
        let shared = Arc::new(Shared { jobs: jobs_tx, events: ev_tx, busy: Busy::default(), shutdown: AtomicBool::new(false) });
        let mut handles = Vec::new();
        for i in 0..workers.max(1) {
            let rx = jobs_rx.clone();
            let sh = shared.clone();
            let h = std::thread::Builder::new().name(format!("voxen-assets-{i}")).spawn(move || {
                while let Ok(job) = rx.recv() {
                    if matches!(job, Job::Shutdown) {
                        break;
                    }
                    if !sh.shutdown.load(Ordering::Acquire) {
                        run_job(&sh, job);
                    }
                    sh.busy.done();
                }
            });
            match h {
                Ok(h) => handles.push(h),
                Err(e) => log::error!("cannot start asset worker thread: {e}"),
            }
        }
        Self { shared, events: ev_rx, next: AtomicU64::new(1), workers: handles }
    }

    /// Queues a scene load; returns the request id carried by its events.
    pub fn request(&self, path: PathBuf) -> u64 {
        let request = self.next.fetch_add(1, Ordering::Relaxed);
        if self.workers.is_empty() {
            // no threads could be started: fail rather than hang
            let error = format!("{}: no asset worker threads", path.display());
            send(&self.shared, AssetEvent::Failed { request, path, error });
            send(&self.shared, AssetEvent::Done { request });
            return request;
        }
        self.shared.busy.add(1);
        if self.shared.jobs.send(Job::Scene { request, path }).is_err() {
            self.shared.busy.done();
        }
        request
    }

    /// All events available now (never blocks).
    pub fn poll(&self) -> Vec<AssetEvent> {
        self.events.try_iter().collect()
    }

    /// Blocks until no job is queued or running, or `timeout` passes; true when idle.
    pub fn wait_idle(&self, timeout: Duration) -> bool {
        let deadline = Instant::now() + timeout;
        let Ok(mut c) = self.shared.busy.count.lock() else { return false };
        while *c > 0 {
            let now = Instant::now();
            if now >= deadline {
                return false;
            }
            match self.shared.busy.zero.wait_timeout(c, deadline - now) {
                Ok((g, _)) => c = g,
                Err(_) => return false,
            }
        }
        true
    }
}

impl Drop for AssetLoader {
    fn drop(&mut self) {
        self.shared.shutdown.store(true, Ordering::Release);
        for _ in 0..self.workers.len() {
            let _ = self.shared.jobs.send(Job::Shutdown);
        }
        for h in self.workers.drain(..) {
            let _ = h.join();
        }
    }
}

/// Applies one event to a scene being streamed in (for `TextureLoaded` of `request`).
pub fn apply_texture(scene: &mut Scene, event: &AssetEvent) -> bool {
    if let AssetEvent::TextureLoaded { index, texture, .. } = event {
        if let Some(slot) = scene.textures.get_mut(*index) {
            *slot = Some(texture.clone());
            return true;
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn missing_file_fails_with_path() {
        let l = AssetLoader::new(2);
        let p = PathBuf::from("/nonexistent/voxen/x.gltf");
        let r = l.request(p.clone());
        assert!(l.wait_idle(Duration::from_secs(10)));
        let ev = l.poll();
        assert!(matches!(&ev[0], AssetEvent::Failed { request, path, error } if *request == r && *path == p && error.contains("x.gltf")));
        assert!(matches!(ev[1], AssetEvent::Done { request } if request == r));
        assert!(l.poll().is_empty());
    }
}
