//! Columns of numbers as a Parquet file, written from the column buffers themselves: every
//! column REQUIRED DOUBLE (a non-finite value is stored as it is), row groups of `GROUP_ROWS`,
//! uncompressed (the crate is built without codecs; a reader compresses if it wants to).

use crate::files::FileError;
use std::path::Path;

/// Rows per row group: large enough for column statistics to matter, small enough that a reader
/// can take one group at a time.
const GROUP_ROWS: usize = 1 << 20;

/// Writes `columns` (each as long as the first) under `names` to `path`, by way of a partial
/// file renamed at the end, so that a reader never sees half a table.
pub fn write(path: &Path, names: &[&str], columns: &[Vec<f64>]) -> Result<(), FileError> {
    use parquet::data_type::DoubleType;
    let err =
        |e: parquet::errors::ParquetError| FileError::Content(format!("{}: {e}", path.display()));
    let fields: Vec<String> = names
        .iter()
        .map(|n| format!("REQUIRED DOUBLE {n};"))
        .collect();
    let schema = parquet::schema::parser::parse_message_type(&format!(
        "message hydrowave_run {{ {} }}",
        fields.join(" ")
    ))
    .map_err(err)?;
    let tmp = path.with_extension("parquet.partial");
    let file = std::fs::File::create(&tmp).map_err(FileError::io(&tmp))?;
    let props = parquet::file::properties::WriterProperties::builder().build();
    let mut writer =
        parquet::file::writer::SerializedFileWriter::new(file, schema.into(), props.into())
            .map_err(err)?;
    let rows = columns.first().map_or(0, Vec::len);
    for start in (0..rows.max(1)).step_by(GROUP_ROWS) {
        let range = start..(start + GROUP_ROWS).min(rows);
        let mut group = writer.next_row_group().map_err(err)?;
        for column in columns {
            let Some(mut col) = group.next_column().map_err(err)? else {
                break;
            };
            col.typed::<DoubleType>()
                .write_batch(&column[range.clone()], None, None)
                .map_err(err)?;
            col.close().map_err(err)?;
        }
        group.close().map_err(err)?;
    }
    writer.close().map_err(err)?;
    std::fs::rename(&tmp, path).map_err(FileError::io(path))
}
