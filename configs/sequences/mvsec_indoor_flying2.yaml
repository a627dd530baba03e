# MVSEC indoor_flying2 (Zhu et al., RA-L 2018). Expected under --data-root:
# mvsec/indoor_flying/indoor_flying2_data.hdf5 and indoor_flying2_gt.hdf5 with
# camchain-imucam-indoor_flying.yaml beside them. Window: the segment ESVO2's published results
# cover (take-off and landing skipped), relative to the first ground-truth stamp.
name: mvsec_indoor_flying2
paper_name: indoor2
dataset: mvsec
path: mvsec/indoor_flying/indoor_flying2_data.hdf5
window_absolute: false
window_start_s: 45.06
window_end_s: 69.31
twin_preset: mvsec_indoor_flying2
