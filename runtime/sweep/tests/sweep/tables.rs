//! The Parquet table read back: schema, metadata and values match the CSV.

use crate::common::{self, Grid};
use arrow_array::{Array, Float64Array, Int64Array, StringArray};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use vehron_sweep::Shard;

#[test]
fn the_parquet_table_holds_the_csv_rows_typed() {
    let grid = Grid::new(vec![1800.0, -1.0], vec![0.0, 700.0], common::highway(2.0, 1.0));
    let dir = tempfile::tempdir().unwrap();
    common::run(&grid, dir.path(), &common::identity("pq"), 2, Shard::ALL).unwrap();
    let f = std::fs::File::open(dir.path().join("results.parquet")).unwrap();
    let b = ParquetRecordBatchReaderBuilder::try_new(f).unwrap();
    let kv: Vec<(String, String)> =
        b.metadata().file_metadata().key_value_metadata().unwrap().iter().filter(|k| k.key.starts_with("vehron.")).map(|k| (k.key.clone(), k.value.clone().unwrap())).collect();
    assert_eq!(kv[0], ("vehron.tables_format_version".into(), "1".into()));
    assert_eq!(kv[1], ("vehron.program_version".into(), "0.1.0".into()));
    assert_eq!(kv[2].1, common::identity("pq").spec_sha256());
    assert_eq!(b.metadata().file_metadata().created_by(), Some("vehron-sweep"));
    let batches: Vec<_> = b.build().unwrap().map(Result::unwrap).collect();
    assert_eq!(batches.len(), 1);
    let t = &batches[0];
    assert_eq!(t.num_rows(), 4);
    let col = |n: &str| t.column(t.schema().index_of(n).unwrap()).clone();
    let index = col("case_index");
    assert_eq!(index.as_any().downcast_ref::<Int64Array>().unwrap().values(), &[0, 1, 2, 3]);
    let mass = col("vehicle.mass_kg");
    let mass = mass.as_any().downcast_ref::<Float64Array>().unwrap();
    assert_eq!((mass.value(0), mass.value(1)), (1800.0, 1800.0));
    assert!(mass.is_null(2) && mass.is_null(3), "a case that could not be built has null values");
    let status = col("status");
    let status = status.as_any().downcast_ref::<StringArray>().unwrap();
    assert_eq!((0..4).map(|i| status.value(i)).collect::<Vec<_>>(), ["ok", "ok", "failed", "failed"]);

    // the same figure as the CSV, to the bit
    let mut r = csv::Reader::from_path(dir.path().join("results.csv")).unwrap();
    let k = r.headers().unwrap().iter().position(|h| h == "energy_wh").unwrap();
    let csv_energy: Vec<String> = r.records().map(|x| x.unwrap()[k].to_string()).collect();
    let energy = col("energy_wh");
    let energy = energy.as_any().downcast_ref::<Float64Array>().unwrap();
    assert_eq!(csv_energy[1].parse::<f64>().unwrap().to_bits(), energy.value(1).to_bits());
    assert!(energy.is_null(2) && csv_energy[2].is_empty());
}
