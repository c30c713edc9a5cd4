//! One chunk as a Parquet file: a long table, one row per (learner, trial), zstd-compressed, the config,
//! schedule, chunk and format version in the file's key-value metadata.
//!
//! Columns: `schedule` (name), `learner`, `trial` (from 0), `kind` (`unassisted`, `coached`, `test`),
//! `error_m` (null for a miss), `score`, `alpha`, `c`, `skill_0`, `skill_1`, `timing_error_s`,
//! `velocity_rmse_m_per_s` (null where not measured), and per session, repeated on each of its rows,
//! `session_total_reward` and `session_ticks`. Measured values are single-precision floats (a
//! `LearnerRecord` holds them rounded to `f32`), the knobs and reward doubles, all byte-stream-split, so a
//! chunk read back equals the chunk written bit for bit.

use super::config::SweepConfig;
use super::record::LearnerRecord;
use super::store::Chunk;
use crate::{Error, Result};
use parquet::basic::{Compression, Encoding, ZstdLevel};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, FloatType, Int32Type, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{ChunkReader, FileReader};
use parquet::file::serialized_reader::SerializedFileReader;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::ColumnPath;
use std::sync::Arc;

/// The `coachgym.format` metadata value of every file of a sweep's dataset.
pub const FORMAT: &str = "coachgym-sweep-dataset";
/// The `coachgym.version` this build writes and reads.
pub const VERSION: u32 = 2;

const SCHEMA: &str = "message coachgym_sweep {
  required binary schedule (STRING);
  required int64 learner;
  required int32 trial;
  required binary kind (STRING);
  optional float error_m;
  required float score;
  required double alpha;
  required double c;
  optional float skill_0;
  optional float skill_1;
  optional float timing_error_s;
  optional float velocity_rmse_m_per_s;
  required double session_total_reward;
  required int64 session_ticks;
}";

/// Columns of measured values (single precision) and the session reward (double): numbers that neither repeat
/// nor compress as dictionaries.
const MEASURED: [&str; 7] = [
    "error_m",
    "score",
    "skill_0",
    "skill_1",
    "timing_error_s",
    "velocity_rmse_m_per_s",
    "session_total_reward",
];

fn pq(what: &str) -> impl FnOnce(parquet::errors::ParquetError) -> Error + '_ {
    move |e| Error::Argument(format!("{what}: {e}"))
}

/// What a file's metadata says about it.
#[derive(Debug, Clone, PartialEq)]
pub struct FileInfo {
    /// Format name and version.
    pub format: (String, u32),
    /// The config as JSON.
    pub config: serde_json::Value,
    /// Schedule index and name.
    pub schedule: (usize, String),
    /// Chunk index.
    pub chunk: u64,
}

fn properties(config: &SweepConfig, chunk: &Chunk) -> Result<WriterProperties> {
    let kv = |k: &str, v: String| KeyValue::new(format!("coachgym.{k}"), v);
    let mut b = WriterProperties::builder()
        .set_compression(Compression::ZSTD(
            ZstdLevel::try_new(6).map_err(pq("zstd level"))?,
        ))
        .set_created_by(format!("coachgym {}", env!("CARGO_PKG_VERSION")))
        .set_key_value_metadata(Some(vec![
            kv("format", FORMAT.into()),
            kv("version", VERSION.to_string()),
            kv("config", serde_json::to_string(config)?),
            kv("schedule", chunk.schedule.to_string()),
            kv("schedule_name", chunk.name.clone()),
            kv("chunk", chunk.chunk.to_string()),
        ]));
    for c in MEASURED {
        let p = ColumnPath::from(c);
        b = b
            .set_column_dictionary_enabled(p.clone(), false)
            .set_column_encoding(p, Encoding::BYTE_STREAM_SPLIT);
    }
    Ok(b.build())
}

/// Column `k` of every trial of every record, `None` for null.
fn column(c: &Chunk, n: usize, k: usize) -> Vec<Option<f64>> {
    let at = |v: &[Option<f64>], t: usize| v.get(t).copied().flatten();
    c.records
        .iter()
        .flat_map(|r| {
            (0..n).map(move |t| match k {
                0 => at(&r.error_m, t),
                1 => Some(r.score[t]),
                2 => Some(r.alpha[t]),
                3 => Some(r.c[t]),
                4 => r.skill.get(t).and_then(|s| s[0]),
                5 => r.skill.get(t).and_then(|s| s[1]),
                6 => at(&r.timing_error_s, t),
                7 => at(&r.velocity_rmse_m_per_s, t),
                _ => Some(r.total_reward),
            })
        })
        .collect()
}

/// Whether column `i` (4..=12, the float columns) is a double (`alpha`, `c`, `session_total_reward`) rather
/// than a single-precision measured value.
fn is_double(i: usize) -> bool {
    matches!(i, 6 | 7 | 12)
}

/// `chunk` of `config` as the bytes of a Parquet file.
pub fn encode(config: &SweepConfig, chunk: &Chunk) -> Result<Vec<u8>> {
    let s = config.schedules.get(chunk.schedule).ok_or_else(|| {
        Error::Argument(format!("schedule {} is not in the config", chunk.schedule))
    })?;
    let protocol = s.protocol();
    let n = protocol.len();
    let schema =
        Arc::new(parquet::schema::parser::parse_message_type(SCHEMA).map_err(pq("schema"))?);
    let props = Arc::new(properties(config, chunk)?);
    let mut out = Vec::new();
    let mut w = SerializedFileWriter::new(&mut out, schema, props).map_err(pq("parquet"))?;
    let mut rg = w.next_row_group().map_err(pq("parquet"))?;
    let rows = chunk.records.len() * n;
    let kinds: Vec<ByteArray> = (0..n)
        .map(|t| {
            let k = protocol.kind(t).map(|k| serde_json::to_value(k).ok());
            let name = k.flatten().and_then(|v| v.as_str().map(String::from));
            ByteArray::from(name.unwrap_or_default().as_str())
        })
        .collect();
    let mut index = 0;
    while let Some(mut col) = rg.next_column().map_err(pq("parquet"))? {
        let e = pq("parquet column");
        match index {
            0 => col.typed::<ByteArrayType>().write_batch(
                &vec![ByteArray::from(chunk.name.as_str()); rows],
                None,
                None,
            ),
            1 => {
                let v: Vec<i64> = chunk
                    .records
                    .iter()
                    .flat_map(|r| std::iter::repeat_n(r.learner as i64, n))
                    .collect();
                col.typed::<Int64Type>().write_batch(&v, None, None)
            }
            2 => {
                let v: Vec<i32> = (0..rows).map(|i| (i % n) as i32).collect();
                col.typed::<Int32Type>().write_batch(&v, None, None)
            }
            3 => {
                let v: Vec<ByteArray> = (0..rows).map(|i| kinds[i % n].clone()).collect();
                col.typed::<ByteArrayType>().write_batch(&v, None, None)
            }
            4..=12 => {
                let v = column(chunk, n, index - 4);
                let def: Vec<i16> = v.iter().map(|x| x.is_some() as i16).collect();
                let values = v.iter().flatten().copied();
                if is_double(index) {
                    let w = col.typed::<DoubleType>();
                    let def = (w.get_descriptor().max_def_level() > 0).then_some(&def[..]);
                    w.write_batch(&values.collect::<Vec<f64>>(), def, None)
                } else {
                    // Exact: a record holds its measured values rounded to f32 already.
                    let w = col.typed::<FloatType>();
                    let def = (w.get_descriptor().max_def_level() > 0).then_some(&def[..]);
                    w.write_batch(&values.map(|x| x as f32).collect::<Vec<f32>>(), def, None)
                }
            }
            _ => {
                let v: Vec<i64> = chunk
                    .records
                    .iter()
                    .flat_map(|r| std::iter::repeat_n(r.ticks as i64, n))
                    .collect();
                col.typed::<Int64Type>().write_batch(&v, None, None)
            }
        }
        .map_err(e)?;
        col.close().map_err(pq("parquet"))?;
        index += 1;
    }
    rg.close().map_err(pq("parquet"))?;
    w.close().map_err(pq("parquet"))?;
    Ok(out)
}

fn info_of<R: ChunkReader + 'static>(
    r: &SerializedFileReader<R>,
) -> std::result::Result<FileInfo, String> {
    let kv = r.metadata().file_metadata().key_value_metadata();
    let get = |k: &str| {
        kv.and_then(|kv| kv.iter().find(|x| x.key == format!("coachgym.{k}")))
            .and_then(|x| x.value.clone())
            .ok_or_else(|| format!("its metadata has no coachgym.{k}"))
    };
    let num = |k: &str| -> std::result::Result<u64, String> {
        get(k)?
            .parse()
            .map_err(|_| format!("coachgym.{k} is not a number"))
    };
    Ok(FileInfo {
        format: (get("format")?, num("version")? as u32),
        config: serde_json::from_str(&get("config")?)
            .map_err(|e| format!("coachgym.config: {e}"))?,
        schedule: (num("schedule")? as usize, get("schedule_name")?),
        chunk: num("chunk")?,
    })
}

/// Reads every value of column `i` of row group `g`: the values and, for an optional column, the
/// definition levels.
macro_rules! read_column {
    ($rg:expr, $i:expr, $t:ty, $rows:expr) => {{
        let mut r = parquet::column::reader::get_typed_column_reader::<$t>(
            $rg.get_column_reader($i).map_err(|e| e.to_string())?,
        );
        let (mut values, mut def) = (Vec::new(), Vec::new());
        let optional = r_def(&*$rg, $i);
        let (records, _, _) = r
            .read_records($rows, optional.then_some(&mut def), None, &mut values)
            .map_err(|e| e.to_string())?;
        if records != $rows {
            return Err(format!("column {} has {records} rows, not {}", $i, $rows));
        }
        (values, def)
    }};
}

fn r_def(rg: &dyn parquet::file::reader::RowGroupReader, i: usize) -> bool {
    rg.metadata().column(i).column_descr().max_def_level() > 0
}

/// Reads a chunk file: its metadata, then (when `config` is given and the metadata match it) its records.
/// Errors are one line saying what is wrong with the file (not naming it).
pub fn decode<R: ChunkReader + 'static>(
    reader: R,
    config: &SweepConfig,
) -> std::result::Result<(FileInfo, Chunk), String> {
    let r = SerializedFileReader::new(reader)
        .map_err(|e| format!("it is not a whole Parquet file ({e})"))?;
    let info = info_of(&r)?;
    if info.format != (FORMAT.to_string(), VERSION) {
        return Err(format!(
            "format {} version {} is not {FORMAT} version {VERSION}",
            info.format.0, info.format.1
        ));
    }
    let want = serde_json::to_value(config).map_err(|e| e.to_string())?;
    if info.config != want {
        return Err("it was written by a different config (seed, learners, chunk, level or schedules differ)".into());
    }
    let s = config
        .schedules
        .get(info.schedule.0)
        .ok_or_else(|| format!("schedule index {} is not in the config", info.schedule.0))?;
    let n = s.protocol().len();
    let mut records: Vec<LearnerRecord> = Vec::new();
    for g in 0..r.num_row_groups() {
        let rg = r.get_row_group(g).map_err(|e| e.to_string())?;
        let rows = rg.metadata().num_rows() as usize;
        if n == 0 || rows % n != 0 {
            return Err(format!(
                "a row group has {rows} rows, not a multiple of {n} trials"
            ));
        }
        let (learner, _) = read_column!(rg, 1, Int64Type, rows);
        let mut f: Vec<Vec<Option<f64>>> = Vec::new();
        for k in 0..9 {
            let (values, def) = if is_double(4 + k) {
                read_column!(rg, 4 + k, DoubleType, rows)
            } else {
                let (v, def) = read_column!(rg, 4 + k, FloatType, rows);
                (v.into_iter().map(f64::from).collect(), def)
            };
            let mut it = values.into_iter();
            let col: Vec<Option<f64>> = if def.is_empty() {
                it.map(Some).collect()
            } else {
                def.iter()
                    .map(|d| if *d > 0 { it.next() } else { None })
                    .collect()
            };
            f.push(col);
        }
        let (ticks, _) = read_column!(rg, 13, Int64Type, rows);
        for l in 0..rows / n {
            let t = l * n..(l + 1) * n;
            let req = |k: usize| -> std::result::Result<Vec<f64>, String> {
                f[k][t.clone()]
                    .iter()
                    .map(|x| x.ok_or("a required value is null".to_string()))
                    .collect()
            };
            records.push(LearnerRecord {
                learner: learner[l * n] as u64,
                error_m: f[0][t.clone()].to_vec(),
                score: req(1)?,
                alpha: req(2)?,
                c: req(3)?,
                skill: f[4][t.clone()]
                    .iter()
                    .zip(&f[5][t.clone()])
                    .map(|(a, b)| [*a, *b])
                    .collect(),
                timing_error_s: f[6][t.clone()].to_vec(),
                velocity_rmse_m_per_s: f[7][t.clone()].to_vec(),
                total_reward: f[8][l * n].ok_or("a session reward is null")?,
                ticks: ticks[l * n] as u64,
            });
        }
    }
    let chunk = Chunk {
        schedule: info.schedule.0,
        name: info.schedule.1.clone(),
        chunk: info.chunk,
        records,
    };
    Ok((info, chunk))
}
