//! Reading accessors into typed arrays, with every size checked against the real buffer
//! lengths *before* anything is allocated.
//!
//! Handles every component type (normalised or not), byte strides, the column padding of
//! small matrices, accessors without a buffer view (zeros) and sparse substitution.

use std::borrow::Cow;
use std::path::PathBuf;

use gltf::accessor::{DataType, Dimensions};

use crate::error::SceneError;

/// Reads accessors from resolved buffers.
pub(crate) struct Reader<'a> {
    pub buffers: &'a [Cow<'a, [u8]>],
    /// The `EXT_meshopt_compression` views, decoded (meshopt.rs), by view index: read
    /// instead of their fallback buffer's bytes.
    pub decoded: &'a std::collections::HashMap<usize, Vec<u8>>,
    pub file: PathBuf,
    pub max_elements: u64,
}

fn component_size(t: DataType) -> usize {
    match t {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

/// `(columns, rows)` of a type; vectors and scalars are one column.
fn shape(d: Dimensions) -> (usize, usize) {
    match d {
        Dimensions::Scalar => (1, 1),
        Dimensions::Vec2 => (1, 2),
        Dimensions::Vec3 => (1, 3),
        Dimensions::Vec4 => (1, 4),
        Dimensions::Mat2 => (2, 2),
        Dimensions::Mat3 => (3, 3),
        Dimensions::Mat4 => (4, 4),
    }
}

/// Byte layout of one element.
#[derive(Clone, Copy)]
struct Layout {
    comp: DataType,
    comp_size: usize,
    rows: usize,
    cols: usize,
    /// Bytes between matrix columns (columns start on 4-byte boundaries).
    col_stride: usize,
    /// Bytes of one element, padding included.
    size: usize,
}

impl Layout {
    fn new(comp: DataType, dims: Dimensions) -> Layout {
        let comp_size = component_size(comp);
        let (cols, rows) = shape(dims);
        let col_stride = if cols > 1 {
            (rows * comp_size).div_ceil(4) * 4
        } else {
            rows * comp_size
        };
        Layout {
            comp,
            comp_size,
            rows,
            cols,
            col_stride,
            size: cols * col_stride,
        }
    }

    fn components(&self) -> usize {
        self.rows * self.cols
    }

    fn offset_of(&self, c: usize) -> usize {
        (c / self.rows) * self.col_stride + (c % self.rows) * self.comp_size
    }
}

/// What [`Reader::read`] needs to know of an accessor.
#[derive(Clone, Copy)]
struct AccessorDesc {
    index: usize,
    count: usize,
    normalized: bool,
    layout: Layout,
}

/// The checked bytes of an accessor's buffer view.
struct DenseRegion<'a> {
    bytes: &'a [u8],
    stride: usize,
    /// The accessor's byte offset into the view.
    offset: usize,
}

/// The checked bytes of an accessor's sparse indices and values.
struct SparseRegion<'a> {
    count: usize,
    index_type: DataType,
    index_size: usize,
    index_offset: usize,
    index_bytes: &'a [u8],
    value_offset: usize,
    value_bytes: &'a [u8],
}

/// A value read from one component.
trait Component: Copy + Default {
    fn decode(t: DataType, normalized: bool, b: &[u8]) -> Option<Self>;
}

impl Component for f32 {
    fn decode(t: DataType, normalized: bool, b: &[u8]) -> Option<f32> {
        Some(match t {
            DataType::F32 => f32::from_le_bytes(b.get(..4)?.try_into().ok()?),
            DataType::I8 => {
                let v = f32::from(*b.first()? as i8);
                if normalized {
                    (v / 127.0).max(-1.0)
                } else {
                    v
                }
            }
            DataType::U8 => {
                let v = f32::from(*b.first()?);
                if normalized {
                    v / 255.0
                } else {
                    v
                }
            }
            DataType::I16 => {
                let v = f32::from(i16::from_le_bytes(b.get(..2)?.try_into().ok()?));
                if normalized {
                    (v / 32767.0).max(-1.0)
                } else {
                    v
                }
            }
            DataType::U16 => {
                let v = f32::from(u16::from_le_bytes(b.get(..2)?.try_into().ok()?));
                if normalized {
                    v / 65535.0
                } else {
                    v
                }
            }
            DataType::U32 => {
                let v = u32::from_le_bytes(b.get(..4)?.try_into().ok()?) as f32;
                if normalized {
                    v / u32::MAX as f32
                } else {
                    v
                }
            }
        })
    }
}

impl Component for u32 {
    fn decode(t: DataType, _normalized: bool, b: &[u8]) -> Option<u32> {
        match t {
            DataType::U8 => b.first().map(|&v| u32::from(v)),
            DataType::U16 => Some(u32::from(u16::from_le_bytes(b.get(..2)?.try_into().ok()?))),
            DataType::U32 => Some(u32::from_le_bytes(b.get(..4)?.try_into().ok()?)),
            _ => None,
        }
    }
}

impl<'a> Reader<'a> {
    fn bad(&self, accessor: usize, reason: impl Into<String>) -> SceneError {
        SceneError::BadAccessor {
            file: self.file.clone(),
            accessor,
            reason: reason.into(),
        }
    }

    /// The bytes of a buffer view, checked against its buffer.
    fn view_bytes(&self, view: &gltf::buffer::View) -> Result<&'a [u8], SceneError> {
        if let Some(decoded) = self.decoded.get(&view.index()) {
            return Ok(decoded);
        }
        let buffer = view.buffer().index();
        let data: &'a [u8] = self.buffers.get(buffer).map_or(&[], |b| b.as_ref());
        let start = view.offset() as u64;
        let end = start.saturating_add(view.length() as u64);
        if end > data.len() as u64 {
            return Err(SceneError::ViewOutOfBounds {
                file: self.file.clone(),
                view: view.index(),
                buffer,
                end,
                len: data.len() as u64,
            });
        }
        Ok(&data[start as usize..end as usize])
    }

    /// Checks that `count` elements of `elem_size` bytes, `stride` apart, starting at
    /// `offset`, fit into the view; returns the view's bytes.
    fn checked_region(
        &self,
        accessor: usize,
        view: &gltf::buffer::View,
        offset: usize,
        count: usize,
        elem_size: usize,
        stride: usize,
    ) -> Result<&'a [u8], SceneError> {
        let bytes = self.view_bytes(view)?;
        if count == 0 {
            return Ok(bytes);
        }
        let needed = (stride as u128) * (count as u128 - 1) + elem_size as u128 + offset as u128;
        if needed > bytes.len() as u128 {
            return Err(SceneError::AccessorOutOfBounds {
                file: self.file.clone(),
                accessor,
                view: view.index(),
                needed: u64::try_from(needed).unwrap_or(u64::MAX),
                available: bytes.len() as u64,
            });
        }
        Ok(bytes)
    }

    /// Reads an accessor into `count × components` values: checks every region first, then
    /// allocates, decodes the dense data (zeros without a view) and applies the sparse values.
    fn read<T: Component>(&self, acc: &gltf::Accessor) -> Result<Vec<T>, SceneError> {
        let desc = self.describe(acc)?;
        // Validate everything before allocating.
        let dense = match acc.view() {
            Some(view) => Some(self.dense_region(&desc, &view, acc.offset())?),
            None => None,
        };
        let sparse = match acc.sparse() {
            Some(sp) => Some(self.sparse_region(&desc, &sp)?),
            None => None,
        };
        if dense.is_none() {
            self.check_zero_fill(&desc)?;
        }
        let mut out = vec![T::default(); desc.count * desc.layout.components()];
        if let Some(dense) = dense {
            self.decode_dense(&desc, &dense, &mut out)?;
        }
        if let Some(sparse) = sparse {
            self.apply_sparse(&desc, &sparse, &mut out)?;
        }
        Ok(out)
    }

    /// What [`Reader::read`] needs to know of `acc`, after checking its count against the
    /// element limit.
    fn describe(&self, acc: &gltf::Accessor) -> Result<AccessorDesc, SceneError> {
        let index = acc.index();
        let count = acc.count();
        if count as u64 > self.max_elements {
            return Err(SceneError::AccessorTooLarge {
                file: self.file.clone(),
                accessor: index,
                count: count as u64,
                limit: self.max_elements,
            });
        }
        Ok(AccessorDesc {
            index,
            count,
            normalized: acc.normalized(),
            layout: Layout::new(acc.data_type(), acc.dimensions()),
        })
    }

    /// Decodes one component at the start of `b`, or says its type is not allowed for `T`.
    fn decode_component<T: Component>(
        &self,
        desc: &AccessorDesc,
        b: &[u8],
    ) -> Result<T, SceneError> {
        let comp = desc.layout.comp;
        T::decode(comp, desc.normalized, b).ok_or_else(|| {
            self.bad(
                desc.index,
                format!("component type {comp:?} not allowed here"),
            )
        })
    }

    /// Checks the stride and the extent of the accessor's elements in `view`, `offset` bytes
    /// in; returns the view's bytes and the stride.
    fn dense_region(
        &self,
        desc: &AccessorDesc,
        view: &gltf::buffer::View,
        offset: usize,
    ) -> Result<DenseRegion<'a>, SceneError> {
        let size = desc.layout.size;
        let stride = match view.stride() {
            Some(s) if s < size => {
                return Err(self.bad(
                    desc.index,
                    format!("byteStride {s} is smaller than the {size}-byte element"),
                ))
            }
            Some(s) => s,
            None => size,
        };
        let bytes = self.checked_region(desc.index, view, offset, desc.count, size, stride)?;
        Ok(DenseRegion {
            bytes,
            stride,
            offset,
        })
    }

    /// Checks the sparse count and the extents of the sparse indices and values; returns
    /// their bytes and offsets.
    fn sparse_region(
        &self,
        desc: &AccessorDesc,
        sp: &gltf::accessor::sparse::Sparse,
    ) -> Result<SparseRegion<'a>, SceneError> {
        let (index, count) = (desc.index, desc.count);
        let n = sp.count();
        if n > count {
            return Err(self.bad(
                index,
                format!("sparse count {n} exceeds the accessor count {count}"),
            ));
        }
        let ind = sp.indices();
        let index_type = match ind.index_type() {
            gltf::accessor::sparse::IndexType::U8 => DataType::U8,
            gltf::accessor::sparse::IndexType::U16 => DataType::U16,
            gltf::accessor::sparse::IndexType::U32 => DataType::U32,
        };
        let index_size = component_size(index_type);
        let index_bytes =
            self.checked_region(index, &ind.view(), ind.offset(), n, index_size, index_size)?;
        let vals = sp.values();
        let size = desc.layout.size;
        let value_bytes = self.checked_region(index, &vals.view(), vals.offset(), n, size, size)?;
        Ok(SparseRegion {
            count: n,
            index_type,
            index_size,
            index_offset: ind.offset(),
            index_bytes,
            value_offset: vals.offset(),
            value_bytes,
        })
    }

    /// For an accessor without a buffer view: all zeros (plus sparse values) — nothing backs
    /// the claimed size, so it may not decode to more bytes than the file's buffers hold (at
    /// least 1 MiB).
    fn check_zero_fill(&self, desc: &AccessorDesc) -> Result<(), SceneError> {
        let ncomp = desc.layout.components();
        let claimed = desc.count as u128 * (ncomp * 4) as u128;
        let allowed = self
            .buffers
            .iter()
            .map(|b| b.len() as u128)
            .sum::<u128>()
            .max(1 << 20);
        if claimed > allowed {
            return Err(SceneError::AccessorTooLarge {
                file: self.file.clone(),
                accessor: desc.index,
                count: desc.count as u64,
                limit: u64::try_from(allowed / (ncomp * 4) as u128).unwrap_or(u64::MAX),
            });
        }
        Ok(())
    }

    /// Decodes every element of the (checked) dense region into `out`.
    fn decode_dense<T: Component>(
        &self,
        desc: &AccessorDesc,
        dense: &DenseRegion,
        out: &mut [T],
    ) -> Result<(), SceneError> {
        let layout = &desc.layout;
        for (e, chunk) in out.chunks_exact_mut(layout.components()).enumerate() {
            let at = dense.offset + e * dense.stride;
            for (c, slot) in chunk.iter_mut().enumerate() {
                let o = at + layout.offset_of(c);
                *slot = self.decode_component(desc, dense.bytes.get(o..).unwrap_or(&[]))?;
            }
        }
        Ok(())
    }

    /// Overwrites the elements the sparse indices name with the sparse values, checking
    /// each index against the element count.
    fn apply_sparse<T: Component>(
        &self,
        desc: &AccessorDesc,
        sparse: &SparseRegion,
        out: &mut [T],
    ) -> Result<(), SceneError> {
        let (index, count) = (desc.index, desc.count);
        let layout = &desc.layout;
        let ncomp = layout.components();
        for k in 0..sparse.count {
            let io = sparse.index_offset + k * sparse.index_size;
            let target = u32::decode(
                sparse.index_type,
                false,
                sparse.index_bytes.get(io..).unwrap_or(&[]),
            )
            .ok_or_else(|| self.bad(index, "sparse index cut short"))?
                as usize;
            if target >= count {
                return Err(self.bad(
                    index,
                    format!("sparse index {target} is out of range for {count} elements"),
                ));
            }
            let at = sparse.value_offset + k * layout.size;
            for c in 0..ncomp {
                let o = at + layout.offset_of(c);
                out[target * ncomp + c] =
                    self.decode_component(desc, sparse.value_bytes.get(o..).unwrap_or(&[]))?;
            }
        }
        Ok(())
    }

    fn expect_dims(
        &self,
        acc: &gltf::Accessor,
        allowed: &[Dimensions],
        what: &str,
    ) -> Result<(), SceneError> {
        if allowed.contains(&acc.dimensions()) {
            Ok(())
        } else {
            Err(self.bad(
                acc.index(),
                format!("{what} must be {allowed:?}, found {:?}", acc.dimensions()),
            ))
        }
    }

    /// Reads floats (any component type; normalised integers are mapped to `[0,1]`/`[-1,1]`),
    /// flattened, after checking the type is one of `allowed`.
    pub fn floats(
        &self,
        acc: &gltf::Accessor,
        allowed: &[Dimensions],
        what: &str,
    ) -> Result<Vec<f32>, SceneError> {
        self.expect_dims(acc, allowed, what)?;
        self.read::<f32>(acc)
    }

    /// Reads unsigned integers (`UNSIGNED_BYTE/SHORT/INT` only), flattened.
    pub fn uints(
        &self,
        acc: &gltf::Accessor,
        allowed: &[Dimensions],
        what: &str,
    ) -> Result<Vec<u32>, SceneError> {
        self.expect_dims(acc, allowed, what)?;
        if matches!(
            acc.data_type(),
            DataType::F32 | DataType::I8 | DataType::I16
        ) {
            return Err(self.bad(
                acc.index(),
                format!(
                    "{what} must be unsigned integers, found {:?}",
                    acc.data_type()
                ),
            ));
        }
        self.read::<u32>(acc)
    }
}

/// The number of floats per element of a type.
pub(crate) fn dims_components(d: Dimensions) -> usize {
    let (c, r) = shape(d);
    c * r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matrix_column_padding() {
        let l = Layout::new(DataType::U8, Dimensions::Mat3);
        assert_eq!((l.col_stride, l.size), (4, 12));
        assert_eq!(l.offset_of(3), 4);
        let l = Layout::new(DataType::I16, Dimensions::Mat3);
        assert_eq!((l.col_stride, l.size), (8, 24));
        let l = Layout::new(DataType::F32, Dimensions::Vec3);
        assert_eq!((l.col_stride, l.size), (12, 12));
        assert_eq!(l.offset_of(2), 8);
    }

    #[test]
    fn normalized_decoding() {
        assert_eq!(f32::decode(DataType::I8, true, &[0x81]), Some(-1.0));
        assert_eq!(f32::decode(DataType::I8, true, &[0x80]), Some(-1.0));
        assert_eq!(f32::decode(DataType::U8, true, &[255]), Some(1.0));
        assert_eq!(f32::decode(DataType::U16, true, &[0xff, 0xff]), Some(1.0));
        assert_eq!(f32::decode(DataType::I16, false, &[0xfe, 0xff]), Some(-2.0));
        assert_eq!(u32::decode(DataType::F32, false, &[0, 0, 0, 0]), None);
    }
}
