# DSEC zurich_city_04_e (Gehrig et al., RA-L 2021). Expected under --data-root: the DSEC folder
# dsec/zurich_city_04_e/ (events/{left,right}/events.h5 + rectify_map.h5) with its calibration
# dsec/zurich_city_04_e_calibration/cam_to_cam.yaml (as distributed), and the LiDAR-IMU ground
# truth of zurich_city_04 converted to the left event camera (ES-PTAM's stamped_groundtruth.txt)
# at dsec/zurich_city_04_cam0_10hz.txt. Window: ES-PTAM's evaluation window (DSEC clock, s).
name: dsec_zurich_city_04e
paper_name: city04e
dataset: dsec
path: dsec/zurich_city_04_e
gt: dsec/zurich_city_04_cam0_10hz.txt
window_absolute: true
window_start_s: 36881.685222000
window_end_s: 36893.492973000
twin_preset: dsec_zurich_city_04e
