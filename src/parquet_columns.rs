//! Columns of numbers as a Parquet file, written from the column buffers themselves: every
//! column REQUIRED DOUBLE (a non-finite value is stored as it is), row groups of `GROUP_ROWS`,
//! uncompressed (the crate is built without codecs; a reader compresses if it wants to). The
//! campaign table (`envelope`) is written through the same `write_table`.

use crate::files::FileError;
use std::path::Path;

/// Rows per row group: large enough for column statistics to matter, small enough that a reader
/// can take one group at a time.
const GROUP_ROWS: usize = 1 << 20;

/// The file's writer, as `write_table` hands it to the caller's row groups.
pub type TableWriter = parquet::file::writer::SerializedFileWriter<std::fs::File>;

/// Writes a Parquet table of `fields` (schema lines such as `REQUIRED DOUBLE time;`) named
/// `message` to `path`: `rows` writes the row groups; the file is written under a partial
/// name and renamed at the end, so that a reader never sees half a table.
pub fn write_table(
    path: &Path,
    message: &str,
    fields: &[String],
    rows: impl FnOnce(&mut TableWriter) -> Result<(), parquet::errors::ParquetError>,
) -> Result<(), FileError> {
    let err =
        |e: parquet::errors::ParquetError| FileError::Content(format!("{}: {e}", path.display()));
    let schema = parquet::schema::parser::parse_message_type(&format!(
        "message {message} {{ {} }}",
        fields.join(" ")
    ))
    .map_err(err)?;
    let tmp = path.with_extension("parquet.partial");
    let file = std::fs::File::create(&tmp).map_err(FileError::io(&tmp))?;
    let props = parquet::file::properties::WriterProperties::builder().build();
    let mut writer = TableWriter::new(file, schema.into(), props.into()).map_err(err)?;
    rows(&mut writer).map_err(err)?;
    writer.close().map_err(err)?;
    std::fs::rename(&tmp, path).map_err(FileError::io(path))
}

/// Writes `columns` (each as long as the first) under `names` to `path`.
pub fn write(path: &Path, names: &[&str], columns: &[Vec<f64>]) -> Result<(), FileError> {
    use parquet::data_type::DoubleType;
    let fields: Vec<String> = names
        .iter()
        .map(|n| format!("REQUIRED DOUBLE {n};"))
        .collect();
    let rows = columns.first().map_or(0, Vec::len);
    write_table(path, "hydrowave_run", &fields, |writer| {
        for start in (0..rows.max(1)).step_by(GROUP_ROWS) {
            let range = start..(start + GROUP_ROWS).min(rows);
            let mut group = writer.next_row_group()?;
            for column in columns {
                let Some(mut col) = group.next_column()? else {
                    break;
                };
                col.typed::<DoubleType>()
                    .write_batch(&column[range.clone()], None, None)?;
                col.close()?;
            }
            group.close()?;
        }
        Ok(())
    })
}
