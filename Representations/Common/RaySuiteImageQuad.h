// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Draws a ray caster's picture into the current render window: premultiplied
// RGBA and a depth per pixel, as one full-screen quad with depth test, so
// the picture hides and is hidden by the geometry ParaView draws (the Fluid
// Surface and Task Volume mappers both end their Render with it).

#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderUtilities.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkSmartPointer.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <memory>
#include <string>

namespace raysuite
{

class ImageQuad
{
public:
  /// Returns false (nothing drawn) when the shader does not compile.
  /// covered: the pixels [x0, x1) x [y0, y1) of the picture outside which it
  /// is transparent, drawn alone (a software OpenGL shades every fragment
  /// of the quad otherwise); null: all of them.
  bool Draw(vtkRenderer* renderer, int width, int height, const unsigned char* rgba,
    const float* depth, const int* covered = nullptr)
  {
    auto* window = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
    if (!window)
      return false;
    if (!this->Color)
    {
      this->Color = vtkSmartPointer<vtkTextureObject>::New();
      this->Depth = vtkSmartPointer<vtkTextureObject>::New();
    }
    this->Color->SetContext(window);
    this->Depth->SetContext(window);
    this->Color->Create2DFromRaw(
      width, height, 4, VTK_UNSIGNED_CHAR, const_cast<unsigned char*>(rgba));
    this->Depth->CreateDepthFromRaw(
      width, height, vtkTextureObject::Float32, VTK_FLOAT, const_cast<float*>(depth));
    if (!this->Quad)
    {
      std::string fragment = vtkOpenGLRenderUtilities::GetFullScreenQuadFragmentShaderTemplate();
      vtkShaderProgram::Substitute(fragment, "//VTK::FSQ::Decl",
        "uniform sampler2D surfaceColor;\nuniform sampler2D surfaceDepth;\n");
      vtkShaderProgram::Substitute(fragment, "//VTK::FSQ::Impl",
        "  vec4 c = texture2D(surfaceColor, texCoord);\n"
        "  if (c.a == 0.0) { discard; }\n"
        "  gl_FragData[0] = c;\n"
        "  gl_FragDepth = texture2D(surfaceDepth, texCoord).r;\n");
      this->Quad = std::make_unique<vtkOpenGLQuadHelper>(window,
        vtkOpenGLRenderUtilities::GetFullScreenQuadVertexShader().c_str(), fragment.c_str(), "");
    }
    else
      window->GetShaderCache()->ReadyShaderProgram(this->Quad->Program);
    if (!this->Quad->Program || !this->Quad->Program->GetCompiled())
      return false;
    vtkOpenGLState* state = window->GetState();
    vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
    vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
    vtkOpenGLState::ScopedglEnableDisable scissorTest(state, GL_SCISSOR_TEST);
    vtkOpenGLState::ScopedglScissor scissor(state);
    vtkOpenGLState::ScopedglBlendFuncSeparate blendFunction(state);
    if (covered)
    {
      if (covered[1] <= covered[0] || covered[3] <= covered[2])
        return true; // transparent everywhere: nothing to draw
      int size[2], origin[2];
      renderer->GetTiledSizeAndOrigin(&size[0], &size[1], &origin[0], &origin[1]);
      state->vtkglEnable(GL_SCISSOR_TEST);
      state->vtkglScissor(origin[0] + covered[0], origin[1] + covered[2], covered[1] - covered[0],
        covered[3] - covered[2]);
    }
    state->vtkglEnable(GL_DEPTH_TEST);
    // Premultiplied colour: opaque pixels replace, transparent ones blend.
    state->vtkglEnable(GL_BLEND);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    state->vtkglDepthMask(GL_TRUE);
    state->vtkglDepthFunc(GL_LEQUAL);
    this->Color->Activate();
    this->Depth->Activate();
    this->Quad->Program->SetUniformi("surfaceColor", this->Color->GetTextureUnit());
    this->Quad->Program->SetUniformi("surfaceDepth", this->Depth->GetTextureUnit());
    this->Quad->Render();
    this->Color->Deactivate();
    this->Depth->Deactivate();
    return true;
  }

  void Release(vtkWindow* window)
  {
    if (this->Color)
    {
      this->Color->ReleaseGraphicsResources(window);
      this->Depth->ReleaseGraphicsResources(window);
    }
    this->Quad.reset();
  }

private:
  vtkSmartPointer<vtkTextureObject> Color, Depth;
  std::unique_ptr<vtkOpenGLQuadHelper> Quad;
};

} // namespace raysuite
