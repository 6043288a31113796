<!-- Shared options, visuals and materials of every vv_mujoco model.
     vv_mujoco.build_model overwrites the timestep and gravity from its arguments and vv_mujoco.params.GRAVITY. -->
<mujocoinclude>
  <compiler angle="radian" autolimits="true" inertiafromgeom="false"/>
  <option timestep="0.00025" integrator="implicitfast">
    <flag diagexact="enable" contact="disable"/>
  </option>
  <visual>
    <quality shadowsize="1024"/>
    <global offwidth="640" offheight="480"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.62 0.76 0.92" rgb2="0.97 0.98 1" width="256" height="1536"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.36 0.33 0.3" rgb2="0.5 0.47 0.43" width="256" height="256"/>
    <material name="road" texture="grid" texrepeat="4 4"/>
    <material name="body" rgba="0.2 0.45 0.75 0.8"/>
    <material name="wheel" rgba="0.12 0.12 0.12 1"/>
    <material name="spring" rgba="0.85 0.65 0.1 1"/>
  </asset>
  <default>
    <geom contype="0" conaffinity="0"/>
    <site size="0.02" rgba="0.9 0.2 0.2 1"/>
    <tendon width="0.025" material="spring"/>
    <!-- Active suspension force along the suspension [N]; zero unless commanded. -->
    <default class="active">
      <general gainprm="1" ctrllimited="false"/>
    </default>
    <!-- Commanded extra damping on the suspension: force = -ctrl x travel rate [N], ctrl in N s/m (semi-active
         dampers and damping-command environments); zero unless commanded. -->
    <default class="damper_cmd">
      <general gaintype="affine" gainprm="0 0 -1" ctrllimited="false"/>
    </default>
    <!-- Unilateral road element: force = k (ctrl - q) - c q' >= 0, ctrl = road height + (c/k) road rate. -->
    <default class="road_element">
      <general biastype="affine" ctrllimited="false" forcelimited="true" forcerange="0 1e12"/>
    </default>
  </default>
</mujocoinclude>
