//! Resident images: history (ping-pong pairs) and persistent images that live across frames.
//! `ResidentTable` is the pure bookkeeping (which image of a pair is the newest, whether the
//! contents are valid, every subresource's state at the end of the last frame that used it);
//! the executor owns the table and the GPU images. Frames are assumed to be submitted in the
//! order they are recorded (one queue), so the carried states give correct barriers.
use super::compile::Compiled;
use super::resource::{ImageShape, ResidentKind, ResourceKind, ResourceNode, SubState};
use ash::vk;
use std::collections::HashMap;

/// One image of a resident resource.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ResidentState {
    /// Holds data (written or cleared by an earlier frame).
    pub valid: bool,
    /// Per-subresource state at the end of the last frame that used it (empty: never used).
    pub states: Vec<SubState>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ResidentEntry {
    pub kind: ResidentKind,
    pub shape: ImageShape,
    /// The image with the newest contents (a history's last `current`).
    pub newest: u8,
    pub images: [ResidentState; 2],
    /// Number of the last frame (`ResidentTable::finish` call) that declared it.
    pub last_used: u64,
}

/// What a graph needs to know when it is built: per name, the entry's kind, shape, newest
/// image and validity.
#[derive(Clone, Debug, Default)]
pub struct ResidentSnapshot {
    entries: HashMap<String, (ResidentKind, ImageShape, u8, [bool; 2])>,
}

impl ResidentSnapshot {
    fn get(&self, name: &str, kind: ResidentKind, shape: &ImageShape) -> Option<(u8, [bool; 2])> {
        self.entries.get(name).filter(|(k, s, _, _)| *k == kind && s == shape).map(|(_, _, n, v)| (*n, *v))
    }

    /// (current, previous) image indices of a history this frame.
    pub fn history_indices(&self, name: &str, shape: &ImageShape) -> (u8, u8) {
        match self.get(name, ResidentKind::History, shape) {
            Some((newest, _)) => (1 - newest, newest),
            None => (0, 1),
        }
    }

    pub fn valid(&self, name: &str, kind: ResidentKind, shape: &ImageShape, index: u8) -> bool {
        self.get(name, kind, shape).map(|(_, v)| v[index as usize & 1]).unwrap_or(false)
    }
}

/// Frames a resident resource may go undeclared before its images are released.
pub const RESIDENT_KEEP_FRAMES: u64 = 240;

#[derive(Clone, Debug, Default)]
pub struct ResidentTable {
    entries: HashMap<String, ResidentEntry>,
    frame: u64,
}

impl ResidentTable {
    pub fn snapshot(&self) -> ResidentSnapshot {
        ResidentSnapshot {
            entries: self.entries.iter().map(|(k, e)| (k.clone(), (e.kind, e.shape, e.newest, [e.images[0].valid, e.images[1].valid]))).collect(),
        }
    }

    pub fn get(&self, name: &str) -> Option<&ResidentEntry> {
        self.entries.get(name)
    }

    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.entries.keys().map(String::as_str)
    }

    /// Forgets the contents of `name` (its next read gives zeros); its layouts stay known.
    pub fn invalidate(&mut self, name: &str) {
        if let Some(e) = self.entries.get_mut(name) {
            for i in &mut e.images {
                i.valid = false;
            }
        }
    }

    pub fn invalidate_all(&mut self) {
        let names: Vec<String> = self.entries.keys().cloned().collect();
        for n in names {
            self.invalidate(&n);
        }
    }

    /// Drops the entry (its images were recreated).
    pub fn remove(&mut self, name: &str) {
        self.entries.remove(name);
    }

    /// Fills every resident node's image index, validity and initial states from the table
    /// (the authority at execution time; the graph's snapshot may be older). A node whose
    /// entry is missing or has another kind or shape is fresh.
    pub fn prepare(&self, resources: &mut [ResourceNode], output: vk::Extent2D) {
        for r in resources.iter_mut() {
            let ResourceKind::Resident(node) = &mut r.kind else { continue };
            let shape = node.desc.shape(output);
            match self.entries.get(&node.key).filter(|e| e.kind == node.kind && e.shape == shape) {
                Some(e) => {
                    node.index = match (node.kind, node.previous) {
                        (ResidentKind::Persistent, _) => 0,
                        (ResidentKind::History, true) => e.newest,
                        (ResidentKind::History, false) => 1 - e.newest,
                    };
                    let img = &e.images[node.index as usize];
                    node.valid = img.valid;
                    node.initial = img.states.clone();
                }
                None => {
                    node.index = if node.previous { 1 } else { 0 };
                    node.valid = false;
                    node.initial = Vec::new();
                }
            }
        }
    }

    /// Records what the compiled frame left in each resident image: states, validity, and for
    /// histories whose `current` a live pass wrote, which image is now the newest. Entries not
    /// declared for `RESIDENT_KEEP_FRAMES` frames are dropped; their names are returned so that
    /// the owner releases the images.
    pub fn finish(&mut self, resources: &[ResourceNode], compiled: &Compiled, output: vk::Extent2D) -> Vec<String> {
        self.frame += 1;
        for f in &compiled.resident_final {
            let ResourceKind::Resident(node) = &resources[f.resource as usize].kind else { continue };
            let shape = node.desc.shape(output);
            let e = self
                .entries
                .entry(node.key.clone())
                .and_modify(|e| {
                    if e.kind != node.kind || e.shape != shape {
                        *e = ResidentEntry { kind: node.kind, shape, newest: 0, images: Default::default(), last_used: 0 };
                    }
                })
                .or_insert_with(|| ResidentEntry { kind: node.kind, shape, newest: 1, images: Default::default(), last_used: 0 });
            e.last_used = self.frame;
            let img = &mut e.images[node.index as usize & 1];
            img.states = f.states.clone();
            img.valid = node.valid || f.written || f.cleared;
            if node.kind == ResidentKind::History && !node.previous && f.written {
                e.newest = node.index;
            }
        }
        let frame = self.frame;
        let stale: Vec<String> = self.entries.iter().filter(|(_, e)| frame - e.last_used > RESIDENT_KEEP_FRAMES).map(|(k, _)| k.clone()).collect();
        for k in &stale {
            self.entries.remove(k);
        }
        stale
    }
}
