# DSEC zurich_city_04_d (Gehrig et al., RA-L 2021). Expected under --data-root: the DSEC folder
# dsec/zurich_city_04_d/ (events/{left,right}/events.h5 + rectify_map.h5) with its calibration
# dsec/zurich_city_04_d_calibration/cam_to_cam.yaml (as distributed), and the LiDAR-IMU ground
# truth of zurich_city_04 converted to the left event camera (ES-PTAM's stamped_groundtruth.txt)
# at dsec/zurich_city_04_cam0_10hz.txt. Window: ES-PTAM's evaluation window (DSEC clock, s).
name: dsec_zurich_city_04d
paper_name: city04d
dataset: dsec
path: dsec/zurich_city_04_d
gt: dsec/zurich_city_04_cam0_10hz.txt
window_absolute: true
window_start_s: 36740.824203000
window_end_s: 36787.187750000
twin_preset: dsec_zurich_city_04d
