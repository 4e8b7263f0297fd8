//! Fallible allocation of the large buffers a user's arguments size (run outputs, kernel
//! tables, modal matrices): the size is computed with overflow checks and reserved with
//! `Vec::try_reserve_exact`, so a request that cannot be met is a [`FostError::Memory`] naming
//! it, never an abort of the host process.

use crate::error::{FostError, Result};
use ndarray::{Array2, Array3};

/// Bytes of `dims` elements of `size` bytes each, or a memory error when the product overflows.
pub fn bytes(what: &str, dims: &[usize], size: usize) -> Result<usize> {
    dims.iter().try_fold(size, |acc, &d| acc.checked_mul(d)).ok_or_else(|| FostError::memory(what, f64::INFINITY))
}

/// A vector of `count` copies of `value`, its memory reserved first.
pub fn filled<T: Clone>(what: &str, count: usize, value: T) -> Result<Vec<T>> {
    let need = bytes(what, &[count], std::mem::size_of::<T>())?;
    let mut v: Vec<T> = Vec::new();
    v.try_reserve_exact(count).map_err(|_| FostError::memory(what, need as f64))?;
    v.resize(count, value);
    Ok(v)
}

/// An empty vector with room for `count` elements, reserved first.
pub fn with_capacity<T>(what: &str, count: usize) -> Result<Vec<T>> {
    let need = bytes(what, &[count], std::mem::size_of::<T>())?;
    let mut v: Vec<T> = Vec::new();
    v.try_reserve_exact(count).map_err(|_| FostError::memory(what, need as f64))?;
    Ok(v)
}

/// `count` zeros, from the allocator's zeroed memory (`calloc`), so that a large buffer whose
/// pages are never written is never touched either (the kernel maps them to its zero page and
/// backs a page only when it is first written), unlike [`filled`], which writes every element.
pub fn zeroed(what: &str, count: usize) -> Result<Vec<f64>> {
    let need = bytes(what, &[count], std::mem::size_of::<f64>())?;
    if count == 0 {
        return Ok(Vec::new());
    }
    let layout = std::alloc::Layout::array::<f64>(count).map_err(|_| FostError::memory(what, need as f64))?;
    // SAFETY: the layout has a non-zero size (count > 0).
    let ptr = unsafe { std::alloc::alloc_zeroed(layout) }.cast::<f64>();
    if ptr.is_null() {
        return Err(FostError::memory(what, need as f64));
    }
    // SAFETY: `ptr` comes from the global allocator (Vec's own) with the layout of `count` f64s,
    // which is the layout a Vec<f64> of capacity `count` frees with; all-zero bytes are 0.0.
    Ok(unsafe { Vec::from_raw_parts(ptr, count, count) })
}

/// A zeroed (rows, cols) array, its memory reserved first ([`zeroed`]).
pub fn zeros2(what: &str, rows: usize, cols: usize) -> Result<Array2<f64>> {
    let count = rows.checked_mul(cols).ok_or_else(|| FostError::memory(what, f64::INFINITY))?;
    let v = zeroed(what, count)?;
    Array2::from_shape_vec((rows, cols), v).map_err(|e| FostError::input(what, e.to_string()))
}

/// A zeroed (rows, cols) array whose buffer the kernel is asked to back with transparent huge
/// pages (Linux `madvise(MADV_HUGEPAGE)`, advisory): a run's output of several MB is written
/// once, in order, and with 4 KiB pages each page costs a fault of a microsecond or more on
/// first write, a sizeable part of a fast run's time. Only whole 2 MiB pages on 2 MiB
/// boundaries can be huge, so a buffer of at least half a huge page is placed at such a
/// boundary inside a larger zeroed allocation (the array's data starts there; the slack on
/// either side is never written, so never backed) and its last page is rounded up to a whole
/// huge page. Without this a 3.5 MB series held one huge page at best.
pub fn zeros2_huge(what: &str, rows: usize, cols: usize) -> Result<Array2<f64>> {
    #[cfg(target_os = "linux")]
    {
        const PER: usize = HUGE / std::mem::size_of::<f64>();
        let count = rows.checked_mul(cols).ok_or_else(|| FostError::memory(what, f64::INFINITY))?;
        if count >= PER / 2 {
            let pages = count.div_ceil(PER) * PER;
            let v = zeroed(what, pages + PER)?;
            // f64s are 8-aligned, so the distance to the next boundary is whole elements.
            let off = (HUGE - v.as_ptr() as usize % HUGE) % HUGE / std::mem::size_of::<f64>();
            advise_huge_pages(&v[off..off + pages]);
            return ndarray::Array1::from_vec(v)
                .slice_move(ndarray::s![off..off + count])
                .into_shape_with_order((rows, cols))
                .map_err(|e| FostError::input(what, e.to_string()));
        }
    }
    zeros2(what, rows, cols)
}

/// Bytes of a transparent huge page (x86-64, aarch64 with 4 KiB base pages).
#[cfg(target_os = "linux")]
const HUGE: usize = 2 << 20;

#[cfg(target_os = "linux")]
fn advise_huge_pages(v: &[f64]) {
    let start = v.as_ptr() as usize;
    let end = start + std::mem::size_of_val(v);
    let (a, b) = (start.next_multiple_of(HUGE), end / HUGE * HUGE);
    if b > a {
        // SAFETY: [a, b) lies inside the live allocation of `v`; MADV_HUGEPAGE only changes
        // how the kernel backs it, never its contents. The call is advisory: an error (no THP
        // support) leaves ordinary pages, so its result is ignored.
        unsafe {
            libc::madvise(a as *mut libc::c_void, b - a, libc::MADV_HUGEPAGE);
        }
    }
}

/// A zeroed (a, b, c) array, its memory reserved first.
pub fn zeros3(what: &str, a: usize, b: usize, c: usize) -> Result<Array3<f64>> {
    let count = bytes(what, &[a, b, c], 1)?;
    let v = zeroed(what, count)?;
    Array3::from_shape_vec((a, b, c), v).map_err(|e| FostError::input(what, e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_what_cannot_be_reserved() {
        // isize::MAX bytes can never be reserved (Rust's allocation limit): an error, no abort
        let err = filled::<f64>("huge", usize::MAX / 16, 0.0).unwrap_err();
        assert!(matches!(err, FostError::Memory { .. }), "{err}");
        assert!(err.to_string().starts_with("huge: cannot reserve "), "{err}");
        let err = zeros3("overflow", usize::MAX, 2, 2).unwrap_err();
        assert!(err.to_string().contains("overflow"), "{err}");
        let ok = zeros2("small", 3, 4).unwrap();
        assert_eq!(ok.shape(), &[3, 4]);
        assert!(ok.iter().all(|&x| x == 0.0));
    }

    /// A large buffer starts on a huge-page boundary (Linux), a small one is a plain one;
    /// both are zeroed arrays of standard layout that can be written whole, and an impossible
    /// size is an error.
    #[test]
    fn huge_page_buffers_are_aligned_zeroed_arrays() {
        for (rows, cols) in [(72_001, 6), (100, 6), (0, 6), (1 << 17, 2)] {
            let mut a = zeros2_huge("series", rows, cols).unwrap();
            assert_eq!(a.dim(), (rows, cols));
            assert!(a.is_standard_layout() && a.iter().all(|&x| x == 0.0));
            #[cfg(target_os = "linux")]
            if rows * cols * 8 >= HUGE / 2 {
                assert_eq!(a.as_ptr() as usize % HUGE, 0, "{rows} x {cols}");
            }
            a.fill(1.5);
            assert_eq!(a.sum(), 1.5 * (rows * cols) as f64);
        }
        assert!(zeros2_huge("overflow", usize::MAX, 2).is_err());
    }
}
