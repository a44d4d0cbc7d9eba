//! Host arrays and out-pointers as slices and references, with NULL checks.

use crate::instance::{ArrayArg, ArrayArgMut, NullArray};
use std::ffi::{CStr, c_char};

/// The host array `p[0..n]`. `n == 0` is an empty slice whatever `p` is; a NULL (or
/// misaligned, which a C host cannot produce for a typed array) `p` with `n > 0` is a
/// [`NullArray`] error naming the parameter.
///
/// # Safety
/// A non-NULL `p` must point to `n` initialized values that stay valid and unaliased by
/// writes for `'a` (the duration of the FMI call).
pub(crate) unsafe fn array<'a, T>(p: *const T, n: usize, name: &'static str) -> ArrayArg<'a, T> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() || !p.is_aligned() {
        return Err(NullArray { name, len: n });
    }
    // SAFETY: non-NULL, aligned, and `n` valid elements by the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// The host output array `p[0..n]` (see [`array()`]).
///
/// # Safety
/// A non-NULL `p` must point to `n` writable values (initialized: plain C scalars or
/// pointers) that nothing else accesses for `'a`.
pub(crate) unsafe fn array_mut<'a, T>(
    p: *mut T,
    n: usize,
    name: &'static str,
) -> ArrayArgMut<'a, T> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() || !p.is_aligned() {
        return Err(NullArray { name, len: n });
    }
    // SAFETY: non-NULL, aligned, `n` writable elements, exclusively ours for the call.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// An out-pointer as a reference, `None` for NULL.
///
/// # Safety
/// A non-NULL `p` must be valid for reads and writes of one `T` for `'a`.
pub(crate) unsafe fn out<'a, T>(p: *mut T) -> Option<&'a mut T> {
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: non-NULL, aligned and valid by the caller's contract.
    Some(unsafe { &mut *p })
}

/// The host's array of C strings as `CStr`s (`None` for NULL entries).
///
/// # Safety
/// As for [`array()`]; every non-NULL entry must be a NUL-terminated string valid for `'a`.
pub(crate) unsafe fn strings<'a>(
    p: *const *const c_char,
    n: usize,
    name: &'static str,
) -> Result<Vec<Option<&'a CStr>>, NullArray> {
    // SAFETY: forwarded from the caller.
    let ptrs = unsafe { array(p, n, name) }?;
    Ok(ptrs
        .iter()
        .map(|&s| {
            // SAFETY: a non-NULL entry is a NUL-terminated string by the caller's contract.
            (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) })
        })
        .collect())
}
