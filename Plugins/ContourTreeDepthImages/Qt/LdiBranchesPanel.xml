<ServerManagerConfiguration>
  <ProxyGroup name="misc">
    <NullProxy name="LDIBranchesPanel" label="LDI Branches panel">
      <Documentation short_help="State of the GUI's LDI Branches panel.">
        The GUI's LDI Branches dock panel registers one of these per session
        (group "raysuite_panels", name "LDIBranches"). It mirrors what the panel
        shows (the rows of its branch tree) and is a way to drive the panel from
        Python in the GUI: set SelectedIds to select tree rows (TreeSelection says what the tree has selected), then Request to
        press a button (1 Show selected, 2 Highlight selected, 3 Simplify to
        selected, 4 Undo, 5 Most persistent), or 6 to give branch ColorBranchId
        the colour ColorRgb as a double-click on its swatch and the colour
        dialog would. pvbatch and pvserver never create one.
      </Documentation>
      <IdTypeVectorProperty name="SelectedIds" repeatable="1" number_of_elements="0">
        <Documentation>Set it to select these branches (stable ids) in the tree, as clicks would; the panel never writes it.</Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="TreeSelection" repeatable="1" number_of_elements="0">
        <Documentation>Stable ids of the rows selected in the tree, in row order (written by the panel).</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="MostPersistentCount" number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>N of the Most persistent button.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MostPersistentAction" number_of_elements="1" default_values="2">
        <Documentation>Action of the Most persistent button (the explorer's Action: 0 Show, 1 Highlight, 2 Simplify).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Request" number_of_elements="1" default_values="0">
        <Documentation>Set to press a button; the panel resets it to 0 when done.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PanelVisible" number_of_elements="1" default_values="0">
        <Documentation>1 while the panel is shown (written by the panel): closed at start, opened when an LDI Reader or Explorer becomes active.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PickedPixel" number_of_elements="2" default_values="-1 -1">
        <Documentation>The pixel (x from the left, y from the bottom) last picked on the active LDI Explorer's picture with ParaView's selection; -1 -1 for none (written by the panel).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="PickedStatus" number_of_elements="1" default_values="">
        <Documentation>What the last pick found, or why it found nothing (written by the panel).</Documentation>
      </StringVectorProperty>
      <IdTypeVectorProperty name="PickedBranchIds" repeatable="1" number_of_elements="0">
        <Documentation>Branch id of every fragment under the picked pixel, front to back (written by the panel).</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="PickedDepths" repeatable="1" number_of_elements="0">
        <Documentation>Depth of every fragment under the picked pixel, front to back (written by the panel).</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="ColorBranchId" number_of_elements="1" default_values="0">
        <Documentation>Branch (stable id) whose colour Request 6 sets.</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="ColorRgb" number_of_elements="3" default_values="1 1 1">
        <Documentation>The colour Request 6 gives it (RGB in [0, 1]).</Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="SourceName" number_of_elements="1" default_values="">
        <Documentation>Registration name of the source whose branches the tree shows ("" for none).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="Status" number_of_elements="1" default_values="">
        <Documentation>The panel's last message (what it did or why it could not).</Documentation>
      </StringVectorProperty>
      <IdTypeVectorProperty name="RowIds" repeatable="1" number_of_elements="0">
        <Documentation>Stable id of every tree row, depth first.</Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="RowParents" repeatable="1" number_of_elements="0">
        <Documentation>Parent row of every row (-1: the root).</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="RowColors" repeatable="1" number_of_elements="0">
        <Documentation>Swatch colour of every row (RGB in [0, 1]).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RowPersistence" repeatable="1" number_of_elements="0">
        <Documentation>Persistence of every row.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RowRanges" repeatable="1" number_of_elements="0">
        <Documentation>Value range (min, max) of every row.</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="RowVolumes" repeatable="1" number_of_elements="0">
        <Documentation>Volume (vertices) of every row.</Documentation>
      </IdTypeVectorProperty>
    </NullProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
