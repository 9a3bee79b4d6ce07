//! Frames in flight: a command buffer, a fence and an acquire semaphore per frame slot.
use super::error::{GfxResult, VkContext};
use super::gpu::Gpu;
use ash::vk;

pub const FRAMES_IN_FLIGHT: usize = 2;

pub struct FrameSlot {
    pub pool: vk::CommandPool,
    pub cmd: vk::CommandBuffer,
    pub fence: vk::Fence,
    pub acquired: vk::Semaphore,
    /// Frame number last submitted with this slot (0 = never).
    pub frame: u64,
}

pub struct FrameRing {
    gpu: Gpu,
    pub slots: Vec<FrameSlot>,
    pub frame: u64,
}

impl FrameRing {
    pub fn new(gpu: &Gpu) -> GfxResult<Self> {
        let dev = gpu.raw();
        let mut slots = Vec::new();
        for i in 0..FRAMES_IN_FLIGHT {
            let pi = vk::CommandPoolCreateInfo::default()
                .queue_family_index(gpu.device().queue_family)
                .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
            // SAFETY: valid device; objects are destroyed in Drop after waiting idle.
            unsafe {
                let pool = dev.create_command_pool(&pi, None).ctx("vkCreateCommandPool")?;
                let ai = vk::CommandBufferAllocateInfo::default().command_pool(pool).command_buffer_count(1).level(vk::CommandBufferLevel::PRIMARY);
                let cmd = dev.allocate_command_buffers(&ai).ctx("vkAllocateCommandBuffers")?[0];
                let fence = dev.create_fence(&vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED), None).ctx("vkCreateFence")?;
                let acquired = dev.create_semaphore(&vk::SemaphoreCreateInfo::default(), None).ctx("vkCreateSemaphore")?;
                gpu.device().set_name(pool, &format!("frame{i}.pool"));
                gpu.device().set_name(cmd, &format!("frame{i}.cmd"));
                gpu.device().set_name(fence, &format!("frame{i}.fence"));
                gpu.device().set_name(acquired, &format!("frame{i}.acquired"));
                slots.push(FrameSlot { pool, cmd, fence, acquired, frame: 0 });
            }
        }
        Ok(Self { gpu: gpu.clone(), slots, frame: 0 })
    }

    /// Starts the next frame: `wait_next` then `start`. Returns (slot, previous frame number of
    /// the slot, 0 when unused).
    pub fn begin(&mut self) -> GfxResult<(usize, u64)> {
        let (slot, prev) = self.wait_next()?;
        self.start(slot)?;
        Ok((slot, prev))
    }

    /// Waits until the next frame's slot is free and reports its previous frame complete
    /// (deferred deletions run). Nothing is reset, so a caller that then skips the frame (window
    /// minimised, swapchain out of date) can simply call this again later.
    pub fn wait_next(&mut self) -> GfxResult<(usize, u64)> {
        let i = ((self.frame + 1) as usize) % FRAMES_IN_FLIGHT;
        let s = &self.slots[i];
        // SAFETY: fence of this ring.
        unsafe { self.gpu.raw().wait_for_fences(&[s.fence], true, u64::MAX) }.ctx("vkWaitForFences")?;
        if s.frame > 0 {
            self.gpu.frame_completed(s.frame);
        }
        Ok((i, s.frame))
    }

    /// Resets slot `i` (from `wait_next`) and begins recording frame `self.frame + 1` into it.
    pub fn start(&mut self, i: usize) -> GfxResult<()> {
        self.frame += 1;
        let dev = self.gpu.raw();
        let s = &mut self.slots[i];
        // SAFETY: the slot's fence has signalled (wait_next), so its command buffer is idle.
        unsafe {
            dev.reset_fences(&[s.fence]).ctx("vkResetFences")?;
            dev.reset_command_buffer(s.cmd, vk::CommandBufferResetFlags::empty()).ctx("vkResetCommandBuffer")?;
            let bi = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            dev.begin_command_buffer(s.cmd, &bi).ctx("vkBeginCommandBuffer")?;
        }
        s.frame = self.frame;
        self.gpu.begin_frame(self.frame);
        Ok(())
    }

    /// Ends and submits slot `i`'s command buffer, waiting on `wait` and signalling `signal`.
    pub fn submit(&self, i: usize, wait: Option<(vk::Semaphore, vk::PipelineStageFlags2)>, signal: Option<vk::Semaphore>) -> GfxResult<()> {
        let dev = self.gpu.raw();
        let s = &self.slots[i];
        let waits: Vec<_> = wait.iter().map(|(sem, st)| vk::SemaphoreSubmitInfo::default().semaphore(*sem).stage_mask(*st)).collect();
        let signals: Vec<_> = signal.iter().map(|sem| vk::SemaphoreSubmitInfo::default().semaphore(*sem).stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)).collect();
        let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(s.cmd)];
        let submit = [vk::SubmitInfo2::default().wait_semaphore_infos(&waits).command_buffer_infos(&cmds).signal_semaphore_infos(&signals)];
        // SAFETY: recording is complete; the fence was reset in begin().
        unsafe {
            dev.end_command_buffer(s.cmd).ctx("vkEndCommandBuffer")?;
            self.gpu.device().queue_submit2(&submit, s.fence).ctx("vkQueueSubmit2")
        }
    }

    /// Returns the memory of every slot's recorded command buffer to the driver (and the
    /// validation layers, which keep per-command-buffer access state): resets each slot's pool
    /// with RELEASE_RESOURCES after waiting for its fence. For measuring what the process
    /// retains (`voxen bench soak`); the next `start` records into a reset buffer as always.
    pub fn release_idle(&mut self) -> GfxResult<()> {
        let dev = self.gpu.raw();
        for s in &self.slots {
            // SAFETY: the fence is this ring's; once it signalled the slot's command buffer is
            // not pending, so its pool may be reset.
            unsafe {
                dev.wait_for_fences(&[s.fence], true, u64::MAX).ctx("vkWaitForFences")?;
                dev.reset_command_pool(s.pool, vk::CommandPoolResetFlags::RELEASE_RESOURCES).ctx("vkResetCommandPool")?;
            }
        }
        Ok(())
    }

    /// Blocks until slot `i`'s submission finished.
    pub fn wait(&self, i: usize) -> GfxResult<()> {
        // SAFETY: fence of this ring.
        unsafe { self.gpu.raw().wait_for_fences(&[self.slots[i].fence], true, u64::MAX) }.ctx("vkWaitForFences")?;
        self.gpu.frame_completed(self.slots[i].frame);
        Ok(())
    }
}

impl Drop for FrameRing {
    fn drop(&mut self) {
        let dev = self.gpu.raw();
        // SAFETY: waiting idle makes every slot's objects unused.
        unsafe {
            let _ = dev.device_wait_idle();
            for s in self.slots.drain(..) {
                dev.destroy_semaphore(s.acquired, None);
                dev.destroy_fence(s.fence, None);
                dev.destroy_command_pool(s.pool, None);
            }
        }
    }
}
