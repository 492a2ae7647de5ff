# Dynamics identified by `purkinje identify-dynamics` for the arm of baxter_left.yaml: per joint the moving link's
# inertial values (link frame, welded links lumped in), replacing the URDF's, and the joint's friction,
# replacing the URDF's damping. Name this file in the arm's YAML as `dynamics: <path>`.
#
# fitted on 9 recording(s), 50021 samples: Random_ang_vel_torq.csv sin_XYZ_10s_T2_5_Tz_4T_r15_ang_vel_torq.csv sin_XYZ_10s_T2_Tz_5T_r10_ang_vel_torq.csv sin_XYZ_10s_T2_Tz_5T_r5_ang_vel_torq.csv sin_XYZ_12_5s_T2_5_Tz_5T_r15_ang_vel_torq.csv sin_XYZ_12s_T2_Tz_6T_r5_ang_vel_torq.csv sin_XYZ_15s_T2_5_Tz_6T_r15_ang_vel_torq.csv sin_XYZ_15s_T2_5_Tz_6T_r18_ang_vel_torq.csv sin_XYZ_8s_T2_Tz_4T_r5_ang_vel_torq.csv
# held out 3, 16660 samples: sin_XYZ_10s_T2_5_Tz_4T_r18_ang_vel_torq.csv sin_XYZ_12s_T2_Tz_6T_r10_ang_vel_torq.csv sin_XYZ_8s_T2_Tz_4T_r10_ang_vel_torq.csv
# Coulomb sign width and URDF prior spread by 9-fold cross-validation; condition number 1.38e+03, 43 base of 70 inertial parameters
#
# held-out files: RMS of (model - recorded) and % of the recorded RMS
#   joint   recorded | URDF           | URDF + spring  | identified    
#            RMS N m | N m    % RMS   | N m    % RMS   | N m    % RMS  
#   left_s0    3.171 |  0.986   31.1   |  0.986   31.1   |  0.474   15.0  
#   left_s1   15.909 | 20.312  127.7   |  0.709    4.5   |  0.505    3.2  
#   left_e0    2.112 |  0.794   37.6   |  0.794   37.6   |  0.333   15.8  
#   left_e1    6.436 |  0.803   12.5   |  0.803   12.5   |  0.223    3.5  
#   left_w0    0.202 |  0.138   68.5   |  0.138   68.5   |  0.090   44.7  
#   left_w1    0.553 |  0.523   94.5   |  0.523   94.5   |  0.088   16.0  
#   left_w2    0.199 |  0.350  176.0   |  0.350  176.0   |  0.028   14.3  

joints: [left_s0, left_s1, left_e0, left_e1, left_w0, left_w1, left_w2]

# The S1 assist spring the torques were identified with; the arm must carry the same one.
identified_with_s1_assist_spring:
  enabled: true
  offset_nm: 37.3
  slope_nm_per_rad: 24.3

links:
  - joint: left_s0
    mass_kg: 5.7026533
    com_m: [0.0016949816, 6.0472545e-05, 0.19124354]
    inertia_com_kgm2: [0.027118198, 0.027118536, 0.0054147964, -7.2628321e-09, -7.6770018e-05, -1.1249168e-06]  # ixx iyy izz ixy ixz iyz
  - joint: left_s1
    mass_kg: 3.0322562
    com_m: [0.11004741, -0.0047207255, -0.0076973444]
    inertia_com_kgm2: [0.001066788, 0.0014184311, 0.0015722686, 0.00014902354, 3.0419637e-05, -4.4615657e-06]  # ixx iyy izz ixy ixz iyz
  - joint: left_e0
    mass_kg: 9.038724
    com_m: [0.0095606698, 0.0017207331, 0.068619747]
    inertia_com_kgm2: [0.051722253, 0.10741416, 0.060618957, -0.0063492746, 0.051625969, 0.0058089912]  # ixx iyy izz ixy ixz iyz
  - joint: left_e1
    mass_kg: 0.96976821
    com_m: [0.1024726, 0.069567449, -0.031060767]
    inertia_com_kgm2: [0.000452113, 0.00057197975, 0.00065402583, -0.00015094442, 6.7394383e-05, 4.5753172e-05]  # ixx iyy izz ixy ixz iyz
  - joint: left_w0
    mass_kg: 2.7139634
    com_m: [-0.013190146, -0.0030779719, 0.12659439]
    inertia_com_kgm2: [0.0047042761, 0.0094442585, 0.0063154747, 0.00089483455, -0.0037510296, 0.00070145512]  # ixx iyy izz ixy ixz iyz
  - joint: left_w1
    mass_kg: 1.1368213
    com_m: [0.084433431, 0.019828055, 0.0088524831]
    inertia_com_kgm2: [0.0016766, 0.0031781662, 0.0019676335, 0.00032461246, 0.00092338925, -0.00020641605]  # ixx iyy izz ixy ixz iyz
  - joint: left_w2
    mass_kg: 0.50892471
    com_m: [0.026259636, 0.00063102509, 0.046170504]
    inertia_com_kgm2: [0.0020879573, 0.001457141, 0.001295301, -5.0024643e-05, 0.00055828591, -6.2478195e-05]  # ixx iyy izz ixy ixz iyz

# The joint supplies viscous qdot + coulomb tanh(qdot / coulomb_velocity) + offset beyond the rigid bodies' torque.
friction:
  viscous_nms_per_rad: [9.8408169e-09, 0.1670665, 3.8724453e-08, 1.23883e-08, 0.038515419, 0.017152869, 2.8504767e-09]
  coulomb_nm: [0.14882493, 0.62017705, 0.3236857, 0.06954406, 0.086524476, 0.015834019, 0.067646304]
  coulomb_velocity_rad_s: [0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02]
  offset_nm: [-0.5162429, -0.60165965, -0.57332018, -0.22383494, 0.15030125, 0.10105264, -0.17458988]
