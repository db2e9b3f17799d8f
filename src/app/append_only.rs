//! Append-only columns of numbers shared between the one writer that appends to them (the
//! solver worker, recording a passage step by step) and any number of readers (the
//! published snapshots), without copying: a [`Column`] is a prefix of the writer's buffer
//! (an `Arc` and a length), so publishing a history costs a pointer per column, not the
//! passage so far.
//!
//! Why it is sound: a buffer's cells are written only by its one [`ColumnWriter`] (not
//! `Clone`, writing through `&mut self`), each cell once, at the writer's length, which
//! only grows; a [`Column`] is made from the writer at its length then, so every cell a
//! reader can see was written before it was made and is never written again. A column
//! reaches another thread through a lock (the snapshot's publication), which orders the
//! writes before the reads. When a buffer is full the writer moves to a new one twice as
//! large (the older columns keep the older buffer), so an append costs O(1) amortised.

use std::cell::UnsafeCell;
use std::ops::Deref;
use std::sync::Arc;

/// A buffer of cells, written once each by its writer.
struct Buffer(Box<[UnsafeCell<f64>]>);

// SAFETY: the cells a shared reference reads (a column's prefix) are never written while
// it is alive: the writer writes only at its own length, at or beyond every column's
// (module documentation).
unsafe impl Sync for Buffer {}

impl Buffer {
    /// A buffer of `capacity` cells holding `values` first.
    fn with(values: &[f64], capacity: usize) -> Arc<Self> {
        let cells = (0..capacity.max(values.len()))
            .map(|i| UnsafeCell::new(values.get(i).copied().unwrap_or(0.0)))
            .collect();
        Arc::new(Self(cells))
    }

    /// Its first `len` cells as numbers.
    ///
    /// SAFETY (for the caller): none of these cells is written while the slice lives.
    unsafe fn prefix(&self, len: usize) -> &[f64] {
        let cells = &self.0[..len];
        // SAFETY: `UnsafeCell<f64>` has the layout of `f64`; the caller guarantees that the
        // cells are not written meanwhile.
        unsafe { std::slice::from_raw_parts(cells.as_ptr().cast::<f64>(), len) }
    }
}

/// The one writer of a column: the column it has appended so far, which only it grows.
#[derive(Default)]
pub struct ColumnWriter(Column);

impl ColumnWriter {
    /// Appends `x`.
    pub fn push(&mut self, x: f64) {
        let Column { buffer, len } = &mut self.0;
        if buffer.as_ref().is_none_or(|b| b.0.len() == *len) {
            let so_far = buffer.as_ref().map_or(&[][..], |b| {
                // SAFETY: only this function writes, and not while it reads these.
                unsafe { b.prefix(*len) }
            });
            *buffer = Some(Buffer::with(so_far, (2 * *len).max(64)));
        }
        if let Some(b) = buffer {
            // SAFETY: the cell at `len` is beyond every column made from this writer (each
            // has at most the length the writer had then), and this writer, borrowed
            // mutably, is its buffer's only one: nobody else reads or writes it meanwhile.
            unsafe { *b.0[*len].get() = x };
            *len += 1;
        }
    }

    /// The column as it is now, shared.
    pub fn column(&self) -> Column {
        self.0.clone()
    }
}

impl Deref for ColumnWriter {
    type Target = [f64];

    fn deref(&self) -> &[f64] {
        &self.0
    }
}

/// A column as published: the numbers its writer had appended when it was made.
#[derive(Clone, Default)]
pub struct Column {
    buffer: Option<Arc<Buffer>>,
    len: usize,
}

impl Deref for Column {
    type Target = [f64];

    fn deref(&self) -> &[f64] {
        match &self.buffer {
            // SAFETY: the first `len` cells were written before this column was made (or,
            // for the writer's own, before this borrow of it) and are not written again
            // (module documentation).
            Some(b) => unsafe { b.prefix(self.len) },
            None => &[],
        }
    }
}

impl<'a> IntoIterator for &'a Column {
    type Item = &'a f64;
    type IntoIter = std::slice::Iter<'a, f64>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl std::fmt::Debug for Column {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl PartialEq for Column {
    fn eq(&self, other: &Self) -> bool {
        **self == **other
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_column_keeps_what_was_appended_when_it_was_made() {
        let mut w = ColumnWriter::default();
        let empty = w.column();
        let mut columns = Vec::new();
        for i in 0..1000 {
            w.push(f64::from(i));
            if i % 97 == 0 {
                columns.push(w.column());
            }
        }
        assert!(empty.is_empty());
        for c in &columns {
            assert!(c.iter().enumerate().all(|(i, x)| *x == i as f64));
        }
        assert_eq!(columns[1].len(), 98);
        assert_eq!(w.len(), 1000);
        assert_eq!(w.column(), w.column());
    }

    #[test]
    fn a_column_is_read_on_another_thread_while_the_writer_appends() {
        let mut w = ColumnWriter::default();
        let (send, receive) = std::sync::mpsc::channel::<Column>();
        let reader = std::thread::spawn(move || {
            receive
                .iter()
                .all(|c| c.iter().enumerate().all(|(i, x)| *x == i as f64))
        });
        for i in 0..20_000 {
            w.push(f64::from(i));
            if i % 10 == 0 {
                send.send(w.column()).expect("the reader");
            }
        }
        drop(send);
        assert!(reader.join().expect("no panic"));
    }
}
