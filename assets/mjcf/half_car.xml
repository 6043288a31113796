<!-- The half car (Jazar and Marzbani 2024, ch. 11): bounce and roll on a left and a right corner. Topology only: vv_mujoco.build_model writes the
     inertia, the corner positions, the suspension tendons, the tires and the anti-roll bars from the parameter object. -->
<mujoco model="half_car">
  <include file="common/defaults.xml"/>
  <worldbody>
    <!-- Side view fixed to the road frame (the car does not translate): body heave, pitch and the road pass
         through it. vv_mujoco.build_model sets its height from the body's. -->
    <camera name="side" mode="fixed" pos="0 -5.5 0.25" xyaxes="1 0 0 0 0 1"/>
    <body name="body" pos="0 0 0.8">
      <joint name="heave" type="slide" axis="0 0 1"/>
      <camera name="chase" mode="track" pos="-6 -4 1.8" xyaxes="0.55 -0.83 0 0.25 0.17 0.95"/>
      <joint name="roll" type="hinge" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="body" type="box" size="0.3 0.9 0.1" material="body"/>
      <site name="cg"/>
      <site name="susp_top_left" pos="0 0.75 0"/>
      <site name="susp_top_right" pos="0 -0.75 0"/>
    </body>
    <body name="wheel_left" pos="0 0.75 0.3">
      <joint name="wheel_left" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="wheel_left" type="cylinder" size="0.3 0.1" zaxis="0 1 0" material="wheel"/>
      <site name="susp_bottom_left" pos="0 0 0"/>
    </body>
    <body name="wheel_right" pos="0 -0.75 0.3">
      <joint name="wheel_right" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <geom name="wheel_right" type="cylinder" size="0.3 0.1" zaxis="0 1 0" material="wheel"/>
      <site name="susp_bottom_right" pos="0 0 0"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="susp_left">
      <site site="susp_top_left"/>
      <site site="susp_bottom_left"/>
    </spatial>
    <spatial name="susp_right">
      <site site="susp_top_right"/>
      <site site="susp_bottom_right"/>
    </spatial>
    <!-- Anti-roll bar: length = roll - (z_wheel_left - z_wheel_right) / track [rad]; build_model writes the coefficients. -->
    <fixed name="arb">
      <joint joint="roll" coef="1"/>
      <joint joint="wheel_left" coef="-1"/>
      <joint joint="wheel_right" coef="1"/>
    </fixed>
  </tendon>
  <actuator>
    <general name="active_left" class="active" tendon="susp_left"/>
    <general name="damper_cmd_left" class="damper_cmd" tendon="susp_left"/>
    <general name="tire_left" class="road_element" joint="wheel_left"/>
    <general name="active_right" class="active" tendon="susp_right"/>
    <general name="damper_cmd_right" class="damper_cmd" tendon="susp_right"/>
    <general name="tire_right" class="road_element" joint="wheel_right"/>
  </actuator>
  <sensor>
    <framelinacc name="body_accel" objtype="site" objname="cg"/>
    <frameangacc name="body_angacc" objtype="site" objname="cg"/>
    <tendonpos name="susp_length_left" tendon="susp_left"/>
    <actuatorfrc name="tire_force_left" actuator="tire_left"/>
    <actuatorfrc name="active_force_left" actuator="active_left"/>
    <tendonpos name="susp_length_right" tendon="susp_right"/>
    <actuatorfrc name="tire_force_right" actuator="tire_right"/>
    <actuatorfrc name="active_force_right" actuator="active_right"/>
  </sensor>
</mujoco>
