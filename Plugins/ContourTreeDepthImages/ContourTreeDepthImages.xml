<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="ContourTreeSegmentation"
                 class="vtkContourTreeSegmentation"
                 label="Contour Tree Segmentation">
      <Documentation
        short_help="Contour tree, branch decomposition and simplification of an image's scalars."
        long_help="Segments a volume into the branches of the contour tree of its point scalars, simplified to the most persistent (or largest) branches.">
        RaySuite ContourTreeDepthImages (thesis section 4.4). The contour tree of
        the piecewise-linear interpolant on the Freudenthal triangulation of the
        grid (ties broken by vertex index) is computed by join and split sweeps
        and merged; its branch decomposition follows the subtree height rule of
        VTK-m. Branches are then kept by persistence or volume: at most Maximum
        Branches, none below the thresholds, optionally only those meeting a value
        range; a discarded branch takes its children with it and hands its
        vertices to the nearest kept ancestor. Output 0 is the image with the
        point arrays BranchId (simplified), UnsimplifiedBranchId and ArcId;
        output 1 a table of all branches; output 2 the tree as polydata
        (critical points and superarcs) to show in the same view.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>A volume (image data) with a one-component point scalar array.</Documentation>
      </InputProperty>
      <StringVectorProperty name="Scalars"
                            command="SetInputArrayToProcess"
                            number_of_elements="5"
                            element_types="0 0 0 0 2"
                            animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point scalars to segment (any numeric type).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="MaximumBranches" label="Maximum Branches"
                         command="SetMaximumBranches" number_of_elements="1" default_values="256">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Branches kept at most, the root included (thesis: 256, so branch ids fit one byte). 0 keeps all.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SortBy" label="Sort By"
                         command="SetSortBy" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Persistence"/>
          <Entry value="1" text="Volume"/>
        </EnumerationDomain>
        <Documentation>Which branches are kept first: the most persistent (|extremum - saddle|) or the largest (vertices of the branch and its descendants). Equal keys keep the shallower branch first.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="PersistenceThreshold" label="Persistence Threshold"
                            command="SetPersistenceThreshold" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Branches less persistent than this are discarded; in scalar units or as a fraction of the scalar range, as Persistence Threshold Mode says.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PersistenceThresholdMode" label="Persistence Threshold Mode"
                         command="SetPersistenceThresholdMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Absolute"/>
          <Entry value="1" text="Relative to Range"/>
        </EnumerationDomain>
        <Documentation>Absolute: the threshold is in scalar units. Relative to Range: it is a fraction (0..1) of the scalar range.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="VolumeThreshold" label="Volume Threshold"
                            command="SetVolumeThreshold" number_of_elements="1" default_values="0">
        <Documentation>Branches with fewer vertices (with their descendants) are discarded.</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="SelectValueRange" label="Select Value Range"
                         command="SetSelectValueRange" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Keep only branches whose saddle-to-extremum value range meets Value Range.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ValueRange" label="Value Range"
                            command="SetValueRange" number_of_elements="2" default_values="0 1">
        <ArrayRangeDomain name="range">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
            <Property name="Scalars" function="ArraySelection"/>
          </RequiredProperties>
        </ArrayRangeDomain>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="SelectValueRange" value="1"/>
        </Hints>
        <Documentation>The value range branches must meet when Select Value Range is on.</Documentation>
      </DoubleVectorProperty>
      <OutputPort name="Segmentation" index="0"/>
      <OutputPort name="Branches" index="1"/>
      <OutputPort name="Contour Tree" index="2"/>
      <Hints>
        <ShowInMenu category="RaySuite"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="sources">
    <SourceProxy name="LDIReader" class="vtkContourTreeDepthImageReader" label="LDI Reader">
      <Documentation short_help="Reads a layered depth image bundle (.ctdi).">
        Reads one view per time step of a bundle written by the Contour Tree
        Depth Image writer: the picture (RGBA, every branch coloured by its mean
        value), the fragment counts and front depth per pixel, and the fragments,
        branches and camera for the LDI Explorer. The bundle's time steps appear
        in the animation toolbar. Corrupt or truncated bundles are rejected with
        an error saying what is wrong.
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0">
        <FileListDomain name="files"/>
        <Documentation>The bundle (.ctdi).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="ViewIndex" label="View Index" command="SetViewIndex" number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Which of the time step's views (cameras) to read, from 0.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfViews" command="GetNumberOfViews" information_only="1">
        <SimpleIntInformationHelper/>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimestepValues" repeatable="1" information_only="1">
        <TimeStepsInformationHelper/>
      </DoubleVectorProperty>
      <Hints>
        <ReaderFactory extensions="ctdi" file_description="RaySuite Contour Tree Depth Images"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="filters">
    <SourceProxy name="LDIExplorer" class="vtkLayeredDepthImageExplorer" label="LDI Explorer">
      <Documentation short_help="Select, simplify and composite the branches of a layered depth image.">
        One exploration step on a layered depth image (the LDI Reader's output or
        another explorer's): select branches (all, by id, by value range, or the
        most persistent / largest N), then show only them, highlight them, or
        simplify (discarded branches become their nearest kept ancestor in every
        fragment; consecutive fragments of one branch merge into the closest).
        Explorers stack; undo or delete the last one to step back. The picture
        (RGBA) is composited front to back with Phong shading from the stored
        normals, branch colours by mean value and view-dependent transparency.
        Output 1 lists the fragments along the ray of Pick Pixel.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <Documentation>A layered depth image: the LDI Reader's or another LDI Explorer's output.</Documentation>
      </InputProperty>
      <IntVectorProperty name="SelectionMode" label="Selection Mode" command="SetSelectionMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="All"/>
          <Entry value="1" text="Branch Ids"/>
          <Entry value="2" text="Value Range"/>
          <Entry value="3" text="Most Persistent"/>
          <Entry value="4" text="Largest"/>
        </EnumerationDomain>
        <Documentation>Which branches are selected.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Action" command="SetAction" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Show Selected"/>
          <Entry value="1" text="Highlight Selected"/>
          <Entry value="2" text="Simplify to Selected"/>
        </EnumerationDomain>
        <Documentation>Show Selected: the others are hidden. Highlight Selected: selected branches in the highlight colour. Simplify to Selected: only the selected branches and their ancestors stay, the others merge into their nearest kept ancestor.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="BranchIds" label="Branch Ids" command="AddBranchId" clean_command="RemoveAllBranchIds"
                            repeat_command="1" number_of_elements_per_command="1" use_index="0" number_of_elements="0">
        <Documentation>Stable branch ids (the Id column of the bundle's branches, the BranchId of Contour Tree Segmentation) for Selection Branch Ids.</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="ValueRange" label="Value Range" command="SetValueRange" number_of_elements="2" default_values="0 1">
        <Documentation>Selection Value Range: branches whose saddle-to-extremum range meets it.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SelectionCount" label="Selection Count" command="SetSelectionCount" number_of_elements="1" default_values="16">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>N of Most Persistent / Largest (the root included; equal keys: shallower first).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Opacity" command="SetOpacity" number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Opacity of every shown branch.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ViewDependentTransparency" label="View-Dependent Transparency" command="SetViewDependentTransparency" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Surfaces seen edge-on become more opaque than those facing the viewer (Hummel et al. 2010).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ShowRootBranch" label="Show Root Branch" command="SetShowRootBranch" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Also draw the root branch (often the region around everything, e.g. a jet's background).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ColorMap" label="Color Map" command="SetColorMap" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="HSV"/>
          <Entry value="1" text="Cool to Warm"/>
        </EnumerationDomain>
        <Documentation>Colours of the branches by the mean of their saddle and extremum values.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="BranchColors" label="Branch Colors" command="AddBranchColor" clean_command="RemoveAllBranchColors"
                            repeat_command="1" number_of_elements_per_command="4" use_index="0" number_of_elements="0"
                            panel_visibility="advanced">
        <Documentation>Colours chosen for single branches over the colour map: branch id, red, green, blue (in [0, 1]) per branch. The LDI Branches panel sets them when a swatch is double-clicked.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="HighlightColor" label="Highlight Color" command="SetHighlightColor" number_of_elements="3" default_values="1 1 0">
        <DoubleRangeDomain name="range" min="0 0 0" max="1 1 1"/>
        <Hints><PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Action" value="1"/></Hints>
        <Documentation>Colour of highlighted branches.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Background" command="SetBackground" number_of_elements="3" default_values="0.32 0.34 0.43">
        <DoubleRangeDomain name="range" min="0 0 0" max="1 1 1"/>
        <Documentation>Colour behind the fragments.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Ambient" command="SetAmbient" number_of_elements="1" default_values="0.25" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Phong ambient coefficient.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Diffuse" command="SetDiffuse" number_of_elements="1" default_values="0.7" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Phong diffuse coefficient.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Specular" command="SetSpecular" number_of_elements="1" default_values="0.25" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Phong specular coefficient.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SpecularPower" command="SetSpecularPower" number_of_elements="1" default_values="24" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1" max="128"/>
        <Documentation>Phong specular exponent.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PickPixel" label="Pick Pixel" command="SetPickPixel" number_of_elements="2" default_values="-1 -1">
        <Documentation>Pixel (x from the left, y from the bottom) whose fragments output 1 lists; -1 -1 for none.</Documentation>
      </IntVectorProperty>
      <OutputPort name="Layered Depth Image" index="0"/>
      <OutputPort name="Picked Fragments" index="1"/>
      <Hints>
        <ShowInMenu category="RaySuite"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="writers">
    <WriterProxy name="ContourTreeDepthImageWriter"
                 class="vtkContourTreeDepthImageWriter"
                 label="Contour Tree Depth Image"
                 supports_parallel="1">
      <Documentation short_help="Layered depth images of a contour tree segmentation, in one HDF5 bundle (.ctdi).">
        Renders the segmentation (the image output of Contour Tree Segmentation)
        into layered depth images (thesis 4.5): every pixel's ray is traversed
        voxel by voxel, voxels whose corners share a branch are taken whole, the
        others sampled, and every change of branch along the ray is a fragment
        with its depth, branch, normal and optionally the scalar value. The
        bundle (plain HDF5, see Documentation/LdiBundleFormat.md) holds the kept
        branches, the cameras and the fragments in compressed-row form; a
        Cinema Spec D data.csv is written next to it. Open it with the LDI Reader.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <Documentation>The image output (port 0) of Contour Tree Segmentation.</Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1">
        <FileListDomain name="files"/>
        <Documentation>The bundle to write (.ctdi).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="CameraMode" label="Camera Mode" command="SetCameraMode"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Fit to Volume"/>
          <Entry value="1" text="Given Camera"/>
          <Entry value="2" text="Orbit"/>
        </EnumerationDomain>
        <Documentation>Fit to Volume: ParaView's Reset Camera view (looking down -z, up +y). Given Camera: the Camera properties (pvpython: copy them from the view, e.g. CameraPosition=view.CameraPosition). Orbit: Orbit Cameras views around the given camera's focal point, about its view up.</Documentation>
      </IntVectorProperty>
      <Property name="CameraFromActiveView" label="Camera from Active View" panel_widget="raysuite_camera_from_active_view">
        <Documentation>A button (GUI): copies the active render view's camera and size into the Camera properties and Resolution, and sets Camera Mode to Given Camera.</Documentation>
      </Property>
      <DoubleVectorProperty name="CameraPosition" command="SetCameraPosition" number_of_elements="3" default_values="0 0 1">
        <Documentation>Camera position (Given Camera, Orbit).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CameraFocalPoint" command="SetCameraFocalPoint" number_of_elements="3" default_values="0 0 0">
        <Documentation>Camera focal point (Given Camera, Orbit).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CameraViewUp" command="SetCameraViewUp" number_of_elements="3" default_values="0 1 0">
        <Documentation>Camera view up (Given Camera, Orbit: the orbit's axis).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CameraViewAngle" command="SetCameraViewAngle" number_of_elements="1" default_values="30">
        <DoubleRangeDomain name="range" min="0.1" max="179"/>
        <Documentation>Vertical view angle in degrees (perspective).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="CameraParallelProjection" command="SetCameraParallelProjection" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Parallel instead of perspective projection.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="CameraParallelScale" command="SetCameraParallelScale" number_of_elements="1" default_values="1">
        <Documentation>Half the view height in world units (parallel projection, Given Camera and Orbit).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="OrbitCameras" label="Orbit Cameras" command="SetOrbitCameras" number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="1" max="360"/>
        <Documentation>Views of an orbit, evenly spaced in angle.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Resolution" command="SetResolution" number_of_elements="2" default_values="1920 1080">
        <IntRangeDomain name="range" min="1 1"/>
        <Documentation>Width and height of every view in pixels.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MaximumLayers" label="Maximum Layers" command="SetMaximumLayers" number_of_elements="1" default_values="64">
        <IntRangeDomain name="range" min="1" max="65535"/>
        <Documentation>Fragments per pixel at most (front to back).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SubCellStep" label="Sub-Cell Step" command="SetSubCellStep" number_of_elements="1" default_values="0.25">
        <DoubleRangeDomain name="range" min="0.001" max="1"/>
        <Documentation>Sampling step inside voxels whose corners lie in different branches, in voxels: smaller places fragments more exactly and costs more time (see Documentation/ContourTreeDepthImages.md).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="StoreScalars" label="Store Scalars" command="SetStoreScalars" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Also store the scalar value at every fragment.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FloatDepth" label="Float Depth" command="SetFloatDepth" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Store depth as float32 instead of 16-bit fixed point over [near, far] (larger, exact).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="DeflateLevel" label="Deflate Level" command="SetDeflateLevel" number_of_elements="1" default_values="6">
        <IntRangeDomain name="range" min="0" max="9"/>
        <Documentation>zlib compression level of the datasets (thesis: 6).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="WriteAllTimeSteps" label="Write All Time Steps" command="SetWriteAllTimeSteps" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Write every time step of the input into the one bundle (else the current one). Data from a trivial producer (Catalyst's adaptor) holds its current step only, which is then written.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TimeStepsPerBundle" label="Time Steps Per Bundle" command="SetTimeStepsPerBundle" number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>In situ (Catalyst): 0 writes a bundle per write; N > 0 makes every write append the input's current time step to the open bundle, which is closed (complete, with its data.csv) once it holds N steps; the next write starts a new bundle (set FileName per bundle). A changed FileName closes the open bundle first; deleting the writer closes a partial one.</Documentation>
      </IntVectorProperty>
      <Property name="CloseBundle" label="Close Bundle" command="CloseBundle" panel_widget="command_button">
        <Documentation>Closes a bundle left open by Time Steps Per Bundle (a partial last one) and writes its data.csv. Catalyst: writer.InvokeCommand("CloseBundle") in catalyst_finalize.</Documentation>
      </Property>
      <IntVectorProperty name="WriteCinemaIndex" label="Write Cinema Index" command="SetWriteCinemaIndex" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Write a Cinema Spec D data.csv next to the bundle.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="KeepBlockEntryFragments" command="SetKeepBlockEntryFragments" number_of_elements="1" default_values="0" panel_visibility="never">
        <BooleanDomain name="bool"/>
        <Documentation>Tests only (a negative control): over several ranks, keep every fragment where a ray enters a rank's block, even where it stays in the same branch.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="RankCounters" command="GetRankCounters" information_only="1">
        <SimpleStringInformationHelper/>
        <Documentation>Every rank's work in the last write, as JSON: a list of objects with rank, fragments_rendered (its block's fragments, all views and time steps), bytes_sent (fragments sent to rank 0) and bytes_received (rank 0). In pvpython: json.loads(writer.GetProperty("RankCounters").GetData()) after writer.UpdatePropertyInformation().</Documentation>
      </StringVectorProperty>
      <Hints>
        <WriterFactory extensions="ctdi" file_description="RaySuite Contour Tree Depth Images"/>
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
