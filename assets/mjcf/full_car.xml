<!-- The full car (Jazar and Marzbani 2024, ch. 12): bounce, pitch and roll on four corners. Topology only: vv_mujoco.build_model writes the
     inertia, the corner positions, the suspension tendons, the tires and the anti-roll bars from the parameter object. -->
<mujoco model="full_car">
  <include file="common/defaults.xml"/>
  <worldbody>
    <!-- Side view fixed to the road frame (the car does not translate): body heave, pitch and the road pass
         through it. vv_mujoco.build_model sets its height from the body's. -->
    <camera name="side" mode="fixed" pos="0 -5.5 0.25" xyaxes="1 0 0 0 0 1"/>
    <body name="body" pos="0 0 0.8">
      <joint name="heave" type="slide" axis="0 0 1"/>
      <camera name="chase" mode="track" pos="-6 -4 1.8" xyaxes="0.55 -0.83 0 0.25 0.17 0.95"/>
      <joint name="pitch" type="hinge" axis="0 1 0"/>
      <joint name="roll" type="hinge" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="body" type="box" size="1.6 0.9 0.1" material="body"/>
      <site name="cg"/>
      <site name="susp_top_fl" pos="1.2 0.75 0"/>
      <site name="susp_top_fr" pos="1.2 -0.75 0"/>
      <site name="susp_top_rl" pos="-1.4 0.75 0"/>
      <site name="susp_top_rr" pos="-1.4 -0.75 0"/>
    </body>
    <body name="wheel_fl" pos="1.2 0.75 0.3">
      <joint name="wheel_fl" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="wheel_fl" type="cylinder" size="0.3 0.1" zaxis="0 1 0" material="wheel"/>
      <site name="susp_bottom_fl" pos="0 0 0"/>
    </body>
    <body name="wheel_fr" pos="1.2 -0.75 0.3">
      <joint name="wheel_fr" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="wheel_fr" type="cylinder" size="0.3 0.1" zaxis="0 1 0" material="wheel"/>
      <site name="susp_bottom_fr" pos="0 0 0"/>
    </body>
    <body name="wheel_rl" pos="-1.4 0.75 0.3">
      <joint name="wheel_rl" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="wheel_rl" type="cylinder" size="0.3 0.1" zaxis="0 1 0" material="wheel"/>
      <site name="susp_bottom_rl" pos="0 0 0"/>
    </body>
    <body name="wheel_rr" pos="-1.4 -0.75 0.3">
      <joint name="wheel_rr" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="wheel_rr" type="cylinder" size="0.3 0.1" zaxis="0 1 0" material="wheel"/>
      <site name="susp_bottom_rr" pos="0 0 0"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="susp_fl">
      <site site="susp_top_fl"/>
      <site site="susp_bottom_fl"/>
    </spatial>
    <spatial name="susp_fr">
      <site site="susp_top_fr"/>
      <site site="susp_bottom_fr"/>
    </spatial>
    <spatial name="susp_rl">
      <site site="susp_top_rl"/>
      <site site="susp_bottom_rl"/>
    </spatial>
    <spatial name="susp_rr">
      <site site="susp_top_rr"/>
      <site site="susp_bottom_rr"/>
    </spatial>
    <!-- Anti-roll bar: length = roll - (z_wheel_fl - z_wheel_fr) / track [rad]; build_model writes the coefficients. -->
    <fixed name="arb_front">
      <joint joint="roll" coef="1"/>
      <joint joint="wheel_fl" coef="-1"/>
      <joint joint="wheel_fr" coef="1"/>
    </fixed>
    <!-- Anti-roll bar: length = roll - (z_wheel_rl - z_wheel_rr) / track [rad]; build_model writes the coefficients. -->
    <fixed name="arb_rear">
      <joint joint="roll" coef="1"/>
      <joint joint="wheel_rl" coef="-1"/>
      <joint joint="wheel_rr" coef="1"/>
    </fixed>
  </tendon>
  <actuator>
    <general name="active_fl" class="active" tendon="susp_fl"/>
    <general name="damper_cmd_fl" class="damper_cmd" tendon="susp_fl"/>
    <general name="tire_fl" class="road_element" joint="wheel_fl"/>
    <general name="active_fr" class="active" tendon="susp_fr"/>
    <general name="damper_cmd_fr" class="damper_cmd" tendon="susp_fr"/>
    <general name="tire_fr" class="road_element" joint="wheel_fr"/>
    <general name="active_rl" class="active" tendon="susp_rl"/>
    <general name="damper_cmd_rl" class="damper_cmd" tendon="susp_rl"/>
    <general name="tire_rl" class="road_element" joint="wheel_rl"/>
    <general name="active_rr" class="active" tendon="susp_rr"/>
    <general name="damper_cmd_rr" class="damper_cmd" tendon="susp_rr"/>
    <general name="tire_rr" class="road_element" joint="wheel_rr"/>
  </actuator>
  <sensor>
    <framelinacc name="body_accel" objtype="site" objname="cg"/>
    <frameangacc name="body_angacc" objtype="site" objname="cg"/>
    <tendonpos name="susp_length_fl" tendon="susp_fl"/>
    <actuatorfrc name="tire_force_fl" actuator="tire_fl"/>
    <actuatorfrc name="active_force_fl" actuator="active_fl"/>
    <tendonpos name="susp_length_fr" tendon="susp_fr"/>
    <actuatorfrc name="tire_force_fr" actuator="tire_fr"/>
    <actuatorfrc name="active_force_fr" actuator="active_fr"/>
    <tendonpos name="susp_length_rl" tendon="susp_rl"/>
    <actuatorfrc name="tire_force_rl" actuator="tire_rl"/>
    <actuatorfrc name="active_force_rl" actuator="active_rl"/>
    <tendonpos name="susp_length_rr" tendon="susp_rr"/>
    <actuatorfrc name="tire_force_rr" actuator="tire_rr"/>
    <actuatorfrc name="active_force_rr" actuator="active_rr"/>
  </sensor>
</mujoco>
