# MVSEC indoor_flying1 (Zhu et al., RA-L 2018). Expected under --data-root:
# mvsec/indoor_flying/indoor_flying1_data.hdf5 and indoor_flying1_gt.hdf5 with
# camchain-imucam-indoor_flying.yaml beside them. Window: the segment ESVO2's published results
# cover (take-off and landing skipped), relative to the first ground-truth stamp.
name: mvsec_indoor_flying1
paper_name: indoor1
dataset: mvsec
path: mvsec/indoor_flying/indoor_flying1_data.hdf5
window_absolute: false
window_start_s: 10.08
window_end_s: 35.91
twin_preset: mvsec_indoor_flying1
