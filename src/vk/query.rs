//! Timestamp queries: a begin/end pair per pass, read back after the frame's fence.
use super::error::{GfxResult, VkContext};
use super::gpu::Gpu;
use ash::vk;

pub const MAX_TIMED_PASSES: u32 = 256;

pub struct TimestampPool {
    gpu: Gpu,
    pub raw: vk::QueryPool,
}

impl TimestampPool {
    pub fn new(gpu: &Gpu, name: &str) -> GfxResult<Self> {
        let info = vk::QueryPoolCreateInfo::default().query_type(vk::QueryType::TIMESTAMP).query_count(MAX_TIMED_PASSES * 2);
        // SAFETY: valid device.
        let raw = unsafe { gpu.raw().create_query_pool(&info, None) }.ctx("vkCreateQueryPool")?;
        gpu.device().set_name(raw, name);
        Ok(Self { gpu: gpu.clone(), raw })
    }

    /// Milliseconds of the first `n` timestamp pairs of the last completed use, by pair index
    /// (pairs not written are left out; call after its fence).
    pub fn read_indexed(&self, n: usize) -> Vec<(usize, f64)> {
        if n == 0 || !self.gpu.device().features.timestamps {
            return Vec::new();
        }
        let n = n.min(MAX_TIMED_PASSES as usize);
        let mut data = vec![[0u64; 2]; n * 2];
        // SAFETY: queries 0..2n were written in the completed submission.
        let r = unsafe {
            self.gpu.raw().get_query_pool_results(self.raw, 0, &mut data, vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WITH_AVAILABILITY)
        };
        if r.is_err() {
            return Vec::new();
        }
        let period = self.gpu.limits().timestamp_period as f64;
        (0..n)
            .filter_map(|i| {
                let (b, e) = (data[2 * i], data[2 * i + 1]);
                (b[1] != 0 && e[1] != 0).then(|| (i, e[0].saturating_sub(b[0]) as f64 * period * 1e-6))
            })
            .collect()
    }
}

impl Drop for TimestampPool {
    fn drop(&mut self) {
        // SAFETY: owners drop pools only after waiting for the frames that used them.
        unsafe { self.gpu.raw().destroy_query_pool(self.raw, None) };
    }
}
