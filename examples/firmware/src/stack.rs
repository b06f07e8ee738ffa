//! Stack use, by painting: cortex-m-rt's `paint-stack` feature fills the RAM between the end
//! of `.bss` (`_stack_end`) and the initial stack pointer (`_stack_start`) with
//! [`cortex_m_rt::STACK_PAINT_VALUE`] at reset; the lowest word that no longer holds it is
//! the deepest the stack has been.

use core::sync::atomic::{AtomicUsize, Ordering};

use cortex_m_rt::STACK_PAINT_VALUE;

unsafe extern "C" {
    /// The lowest address the stack may grow to (cortex-m-rt's linker script).
    static _stack_end: u32;
    /// The initial stack pointer (cortex-m-rt's linker script).
    static _stack_start: u32;
}

/// The deepest stack seen before [`depth_of`] repainted the free part of it (bytes).
static DEEPEST_BEFORE_REPAINT: AtomicUsize = AtomicUsize::new(0);

fn bottom() -> usize {
    // Only the symbol's address is taken; nothing is read through it.
    &raw const _stack_end as usize
}

fn top() -> usize {
    &raw const _stack_start as usize
}

/// The stack's size: RAM beyond `.data`, `.bss` and `.uninit` (bytes).
pub fn size() -> usize {
    top() - bottom()
}

/// The lowest address from `bottom()` on whose word is not the paint.
fn lowest_scrubbed() -> usize {
    let mut addr = bottom();
    while addr < top() {
        // SAFETY: an aligned word of RAM between the linker script's stack bounds.
        let word = unsafe { core::ptr::read_volatile(addr as *const u32) };
        if word != STACK_PAINT_VALUE {
            break;
        }
        addr += 4;
    }
    addr
}

/// The most stack used since reset (bytes): the high-water mark.
pub fn high_water() -> usize {
    let now = top() - lowest_scrubbed();
    now.max(DEEPEST_BEFORE_REPAINT.load(Ordering::Relaxed))
}

/// The stack that `f` uses below the point of its call (bytes), by painting the free stack
/// below this function's frame, calling `f` and finding the lowest word scrubbed. Run with
/// interrupts off or idle: an interrupt taken meanwhile would count as `f`'s.
#[inline(never)]
pub fn depth_of(f: impl FnOnce()) -> usize {
    DEEPEST_BEFORE_REPAINT.fetch_max(high_water(), Ordering::Relaxed);
    let sp = cortex_m::register::msp::read() as usize;
    let mut addr = bottom();
    while addr < sp {
        // SAFETY: free stack below the current stack pointer: no live data is there, and
        // nothing else runs while it is painted.
        unsafe { core::ptr::write_volatile(addr as *mut u32, STACK_PAINT_VALUE) };
        addr += 4;
    }
    f();
    sp.saturating_sub(lowest_scrubbed())
}
