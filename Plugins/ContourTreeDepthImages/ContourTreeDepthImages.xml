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
</ServerManagerConfiguration>
